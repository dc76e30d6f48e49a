// The grammar's translation unit (the only one that includes the X3 grammar): runs the parser on
// one source text and converts the X3 tree (detail/ast.hpp) into detail::Node (detail/sexp.hpp).

#include <cstddef>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "detail/parser_def.hpp"
#include "detail/sexp.hpp"
#include "detail/source.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

namespace rmdp::ppddl::detail {

namespace {

namespace x3 = boost::spirit::x3;
using parser::iterator_type;

/// Converts the X3 tree into Nodes, locating them through the position cache.
class Converter {
 public:
  Converter(const Source& source, const parser::error_handler_type& handler)
      : source_(source), handler_(handler) {}

  Node list(const x3ast::List& list) const {
    const auto range = handler_.position_of(list);
    Node node;
    node.is_list = true;
    node.location = source_.location(offset(range.begin()));
    node.close = source_.location(offset(range.end()) - 1);
    node.children.reserve(list.items.size());
    for (const x3ast::Expr& item : list.items) {
      if (const auto* token = boost::get<x3ast::Token>(&item.get())) {
        Node leaf;
        leaf.text = token->text;
        leaf.location = source_.location(offset(handler_.position_of(*token).begin()));
        node.children.push_back(std::move(leaf));
      } else {
        node.children.push_back(this->list(boost::get<x3::forward_ast<x3ast::List>>(item.get())));
      }
    }
    return node;
  }

 private:
  std::size_t offset(iterator_type i) const {
    return static_cast<std::size_t>(i - source_.text().begin());
  }

  const Source& source_;
  const parser::error_handler_type& handler_;
};

/// The offset to report for an expectation failure at `where`: the next token after blanks and
/// comments, or, when only blanks follow, the end of the last token.
std::size_t offending_offset(const Source& source, iterator_type where) {
  const std::string& text = source.text();
  iterator_type i = where;
  while (i != text.end() && x3::parse(i, text.end(), parser::skipper())) {
  }
  if (i == text.end()) {
    i = where;
    while (i != text.begin() && (i[-1] == ' ' || i[-1] == '\t' || i[-1] == '\n' || i[-1] == '\r')) {
      --i;
    }
  }
  return static_cast<std::size_t>(i - text.begin());
}

}  // namespace

std::vector<Node> parse_source(const Source& source) {
  const std::string& text = source.text();
  std::ostringstream unused_output;
  parser::error_handler_type handler(text.begin(), text.end(), unused_output, source.name());
  parser::Failure failure;
  parser::Nesting nesting{0, max_nesting};
  auto const grammar =
      x3::with<x3::error_handler_tag>(std::ref(handler))[x3::with<parser::failure_tag>(
          std::ref(failure))[x3::with<parser::nesting_tag>(std::ref(nesting))[parser::file()]]];
  std::vector<x3ast::List> lists;
  iterator_type first = text.begin();
  bool ok = false;
  try {
    ok = x3::phrase_parse(first, text.end(), grammar, parser::skipper(), lists);
  } catch (const parser::TooDeep& x) {
    source.fail(static_cast<std::size_t>(x.where - text.begin()),
                "parentheses nested deeper than " + std::to_string(max_nesting));
  } catch (const x3::expectation_failure<iterator_type>& x) {  // thrown outside the entry rule
    failure = {true, x.where(), x.which()};
  }
  if (failure.failed) {
    source.fail(offending_offset(source, failure.where), "expected " + failure.which);
  }
  if (!ok || first != text.end()) {  // cannot happen with `*(!eoi > list)`; kept as a safety net
    source.fail(offending_offset(source, first), "expected '('");
  }
  const Converter convert(source, handler);
  std::vector<Node> nodes;
  nodes.reserve(lists.size());
  for (const x3ast::List& list : lists) nodes.push_back(convert.list(list));
  return nodes;
}

}  // namespace rmdp::ppddl::detail
