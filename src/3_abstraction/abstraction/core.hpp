#pragma once
// The core of a pattern under theta-subsumption. Not installed: the public face is core_of().

#include "homomorphism.hpp"
#include "pattern.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction::detail {

/// Folds patterns onto their cores. Holds a search's scratch buffers: one per thread.
class CoreReducer {
 public:
  explicit CoreReducer(const model::Vocabulary& vocabulary) : vocabulary_(&vocabulary) {}

  /// out = the core of `in` under theta-subsumption (normalised, not canonical).
  void reduce(const Pattern& in, Pattern& out);

 private:
  const model::Vocabulary* vocabulary_;
  HomSearch hom_;
};

}  // namespace rmdp::abstraction::detail
