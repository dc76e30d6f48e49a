#pragma once
// The errors of the model layer: an ill-formed vocabulary, and a tabular RMDP that violates the
// definition of Section 2.

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::model {

/// A relational vocabulary that is ill-formed (duplicate name, unknown type, ill-typed atom).
class VocabularyError : public Error {
 public:
  using Error::Error;
};

/// A compiled RMDP that violates the definition of Section 2 (probabilities, goal, b0, gamma).
class ModelError : public Error {
 public:
  using Error::Error;
};

}  // namespace rmdp::model
