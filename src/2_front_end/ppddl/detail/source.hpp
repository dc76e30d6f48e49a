#pragma once
// Spirit-free internals shared by the grammar TU (parser.cpp), the reader and the lowering: the
// DSL's source text with its line table, so that both front ends locate and show errors alike,
// and the set of sources of one lowering.

#include <string>
#include <vector>

#include "../../dsl/detail/source.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::ppddl::detail {

/// One source text and its name, with the offsets of its line starts (the DSL's).
using dsl::detail::Source;

/// The sources of one lowering (the domain's and the problem's), so that an error at any location
/// shows its source line.
class Sources {
 public:
  void add(const Source* source) { sources_.push_back(source); }
  /// Throws dsl::SyntaxError(message) at `location`, with the line of the source it names.
  [[noreturn]] void fail(const dsl::ast::SourceLocation& location,
                         const std::string& message) const;

 private:
  std::vector<const Source*> sources_;
};

}  // namespace rmdp::ppddl::detail
