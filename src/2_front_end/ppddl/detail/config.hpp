#pragma once
// Types shared by the grammar and its driver (as the DSL's config.hpp): the iterator, the error
// handler (whose position cache annotates the tree), the first expectation failure, and the
// nesting counter that bounds the recursion.

#include <boost/spirit/home/x3/support/utility/error_reporting.hpp>
#include <cstddef>
#include <string>

namespace rmdp::ppddl::detail::parser {

namespace x3 = boost::spirit::x3;

using iterator_type = std::string::const_iterator;
using error_handler_type = x3::error_handler<iterator_type>;

/// The first expectation failure met while parsing (where: the position the failed parser started
/// from, before blanks; which: what was expected).
struct Failure {
  bool failed = false;
  iterator_type where;
  std::string which;
};

/// The lists open at the current position, and the most that may be.
struct Nesting {
  std::size_t depth = 0;
  std::size_t limit = 0;
};

/// Thrown by the grammar at a '(' that would open more than Nesting::limit lists.
struct TooDeep {
  iterator_type where;
};

/// Context tags under which the parse call stores std::reference_wrapper<Failure> and
/// std::reference_wrapper<Nesting>.
struct failure_tag;
struct nesting_tag;

}  // namespace rmdp::ppddl::detail::parser
