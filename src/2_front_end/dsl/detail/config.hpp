#pragma once
// Types shared by the grammar and its driver (as config.hpp in Spirit's rexpr_full example): the
// iterator, the error handler (whose position cache annotates the tree) and the first expectation
// failure, which the rules' on_error records instead of printing.

#include <boost/spirit/home/x3/directive/expect.hpp>
#include <boost/spirit/home/x3/support/utility/error_reporting.hpp>
#include <string>

namespace rmdp::dsl::detail::parser {

namespace x3 = boost::spirit::x3;

using iterator_type = std::string::const_iterator;
using error_handler_type = x3::error_handler<iterator_type>;

/// The first expectation failure met while parsing (where: the position the failed parser started
/// from, before blanks; which: what was expected, e.g. "';'" or "a type name").
struct Failure {
  bool failed = false;
  iterator_type where;
  std::string which;
  /// Set when `which` is a whole message rather than what was expected (a limit of the grammar).
  bool is_message = false;
};

/// Context tag under which the parse call stores a std::reference_wrapper<Failure>.
struct failure_tag;

/// Context tag under which the parse call stores a std::reference_wrapper<std::size_t>: the
/// nesting depth of the effect block being parsed.
struct depth_tag;

/// Thrown where a limit of the grammar is exceeded; which() is the whole message.
struct limit_failure : x3::expectation_failure<iterator_type> {
  using x3::expectation_failure<iterator_type>::expectation_failure;
};

}  // namespace rmdp::dsl::detail::parser
