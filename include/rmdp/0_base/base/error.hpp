#pragma once
// Library exceptions. Every error raised for bad input (a domain file, a model, a policy file)
// derives from rmdp::Error, so that a command line or an embedding program can catch one type and
// print what() verbatim. Programming errors (a parameter out of range given to a setter, an action
// outside A^s) throw std::invalid_argument, as the standard library does.

#include <stdexcept>
#include <string>

namespace rmdp {

/// Base of every exception thrown by rmdp for bad input or an inconsistent model.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rmdp
