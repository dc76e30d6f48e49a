// Errors located in the sources of one lowering.

#include "detail/source.hpp"

#include <string>

#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::ppddl::detail {

void Sources::fail(const dsl::ast::SourceLocation& location, const std::string& message) const {
  for (const Source* source : sources_) {
    if (source->name() == location.file) dsl::detail::fail_at(*source, location, message);
  }
  throw dsl::SyntaxError(location, message, {});
}

}  // namespace rmdp::ppddl::detail
