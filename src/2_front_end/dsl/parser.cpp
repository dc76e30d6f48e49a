// The grammar's translation unit (the only one that includes the X3 grammar): runs the parser on
// one source text and converts the X3 tree (detail/ast.hpp) into the public tree
// (rmdp/2_front_end/dsl/ast.hpp).

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "detail/parser_def.hpp"
#include "detail/source.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::dsl::detail {

namespace {

namespace x3 = boost::spirit::x3;
using parser::iterator_type;

/// Converts the X3 tree of one source into the public tree, locating nodes through the position
/// cache and checking what the grammar cannot (range bounds, number and integer values).
class Converter {
 public:
  using result_type = ast::Item;

  Converter(const Source& source, const parser::error_handler_type& handler)
      : source_(source), handler_(handler) {}

  ast::SourceLocation location(const x3::position_tagged& node) const {
    return source_.location(offset(node));
  }

  ast::Identifier identifier(const x3ast::Ident& node) const { return {node.text, location(node)}; }

  ast::Number number(const x3ast::Number& node) const {
    const char c = node.text.front();
    if (c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'))
      return {0.0, node.text, location(node), node.text, false};
    if (const auto name =
            node.text.find_first_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_");
        name != std::string::npos && node.text.find('-', 1) != std::string::npos &&
        node.text.find('-', 1) < name) {
      // `1 - slip` (blanks or comments may surround the minus).
      const std::string one = node.text.substr(0, node.text.find_first_of(" \t\r\n/-"));
      const std::string parameter = node.text.substr(name);
      if (one != "1")
        source_.fail(offset(node), "only the complement `1 - " + parameter +
                                       "` of a numeric parameter may be written, not " + "`" +
                                       node.text + "`");
      return {0.0, "1 - " + parameter, location(node), parameter, true};
    }
    std::string_view spelling = node.text;
    if (!spelling.empty() && spelling.front() == '+') spelling.remove_prefix(1);
    double value = 0.0;
    auto const [end, error] =
        std::from_chars(spelling.data(), spelling.data() + spelling.size(), value);
    if (error != std::errc() || end != spelling.data() + spelling.size()) {
      source_.fail(offset(node), "number out of range: " + node.text);
    }
    return {value, node.text, location(node)};
  }

  ast::SourceText prolog(const x3ast::Prolog& node) const {
    return {node.text, source_.location(offset(node) + 2)};  // the text starts after `{|`
  }

  ast::Term term(const x3ast::Ident& node) const {
    const char c = node.text.front();
    const bool variable = c == '_' || (c >= 'A' && c <= 'Z');
    return {variable ? ast::Term::Kind::variable : ast::Term::Kind::constant, node.text,
            location(node)};
  }

  ast::Atom atom(const x3ast::Atom& node) const {
    ast::Atom result{location(node), identifier(node.predicate), {}};
    for (const auto& argument : node.arguments) result.arguments.push_back(term(argument));
    return result;
  }

  std::vector<ast::Atom> atoms(const std::vector<x3ast::Atom>& nodes) const {
    std::vector<ast::Atom> result;
    for (const auto& node : nodes) result.push_back(atom(node));
    return result;
  }

  ast::GroundAtom ground_atom(const x3ast::GroundAtom& node) const {
    ast::GroundAtom result{location(node), identifier(node.predicate), {}};
    for (const auto& argument : node.arguments) result.arguments.push_back(identifier(argument));
    return result;
  }

  ast::IncludeRef include_ref(const x3ast::String& path) const {
    return {location(path), path.value, {}, {}};
  }

  // ---- effects

  ast::Outcome outcome(const x3ast::Outcome& node) const {
    ast::Outcome result{location(node), number(node.probability), {}, {}, {}};
    for (const auto& statement : node.statements) {
      if (const auto* line = boost::get<x3ast::EffectLine>(&statement.get())) {
        auto& target = line->add ? result.add : result.del;
        for (const auto& a : line->atoms) target.push_back(atom(a));
      } else {
        result.effects.push_back(effect(statement));
      }
    }
    return result;
  }

  std::vector<ast::Effect> effects(const std::vector<x3ast::EffectStmt>& nodes) const {
    std::vector<ast::Effect> result;
    result.reserve(nodes.size());
    for (const auto& node : nodes) result.push_back(effect(node));
    return result;
  }

  // Recursive like the grammar, hence bounded by max_effect_nesting.
  ast::Effect effect(const x3ast::EffectStmt& node) const {
    struct Visitor {
      using result_type = ast::Effect;
      const Converter& c;
      ast::Effect operator()(const x3ast::EffectLine& x) const {
        if (x.add) return {ast::AddEffect{c.location(x), c.atoms(x.atoms)}};
        return {ast::DelEffect{c.location(x), c.atoms(x.atoms)}};
      }
      ast::Effect operator()(const x3ast::RewardStmt& x) const {
        return {ast::RewardEffect{c.location(x), c.number(x.value)}};
      }
      ast::Effect operator()(const x3::forward_ast<x3ast::WhenStmt>& x) const {
        return {ast::WhenEffect{c.location(x.get()), c.prolog(x.get().condition),
                                c.effects(x.get().effects)}};
      }
      ast::Effect operator()(const x3::forward_ast<x3ast::ForallStmt>& x) const {
        ast::ForallEffect result{c.location(x.get()), {}, c.effects(x.get().effects)};
        for (const auto& p : x.get().variables) result.variables.push_back(c.param(p));
        return {std::move(result)};
      }
      ast::Effect operator()(const x3::forward_ast<x3ast::ProbStmt>& x) const {
        ast::ProbabilisticEffect result{c.location(x.get()), {}};
        for (const auto& b : x.get().branches)
          result.branches.push_back({c.location(b), c.number(b.probability), c.effects(b.effects)});
        return {std::move(result)};
      }
    };
    return boost::apply_visitor(Visitor{*this}, node.get());
  }

  ast::ActionParam param(const x3ast::Param& p) const {
    return {location(p), identifier(p.variable), identifier(p.type)};
  }

  // ---- items

  ast::Item operator()(const x3ast::Domain& node) const {
    return ast::Domain{location(node), identifier(node.name)};
  }

  ast::Item operator()(const x3ast::Include& node) const {
    return ast::Include{location(node), node.path.value, location(node.path)};
  }

  ast::Item operator()(const x3ast::TypeDecl& node) const {
    ast::TypeDecl result{location(node), identifier(node.name), {}};
    for (const auto& super : node.supertypes) result.supertypes.push_back(identifier(super));
    return result;
  }

  ast::Item operator()(const x3ast::Constants& node) const {
    ast::Constants result{location(node), {}};
    for (const auto& group : node.groups) {
      ast::ConstantGroup converted{location(group), {}, identifier(group.type)};
      for (const auto& item : group.items) {
        ast::ConstantItem c{location(item), identifier(item.first), std::nullopt, std::nullopt};
        if (item.last && item.last->text.find('{') != std::string::npos) {
          count_bound(item, c);
        } else if (item.last) {
          c.last = identifier(*item.last);
          const std::string problem = range_problem(item.first.text, item.last->text);
          if (!problem.empty()) {
            source_.fail(offset(item), "invalid range '" + item.first.text + ".." +
                                           item.last->text + "': " + problem);
          }
        }
        converted.items.push_back(std::move(c));
      }
      result.groups.push_back(std::move(converted));
    }
    return result;
  }

  // `first..prefix{n}`: the prefixes agree and the first bound ends in digits (checked as a
  // literal range from first to itself, with the written prefix).
  void count_bound(const x3ast::ConstItem& item, ast::ConstantItem& c) const {
    const std::string& text = item.last->text;
    const std::size_t open = text.find('{');
    const std::string prefix = text.substr(0, open);
    const std::string name = text.substr(open + 1, text.size() - open - 2);
    std::size_t digits = item.first.text.size();
    while (digits > 0 && item.first.text[digits - 1] >= '0' && item.first.text[digits - 1] <= '9')
      --digits;
    const std::string problem =
        digits == item.first.text.size()
            ? std::string("the first bound must end in digits")
            : range_problem(item.first.text, prefix + item.first.text.substr(digits));
    if (!problem.empty())
      source_.fail(offset(item),
                   "invalid range '" + item.first.text + ".." + text + "': " + problem);
    c.last_count = ast::Identifier{name, source_.location(offset(*item.last) + open + 1)};
  }

  ast::Item operator()(const x3ast::PredDecl& node) const {
    ast::PredicateDecl result{location(node), node.kind, {}};
    for (const auto& signature : node.signatures) {
      ast::Signature converted{location(signature), identifier(signature.name), {}};
      for (const auto& type : signature.argument_types) {
        converted.argument_types.push_back(identifier(type));
      }
      result.signatures.push_back(std::move(converted));
    }
    return result;
  }

  ast::Item operator()(const x3ast::Observe& node) const {
    ast::Observe result{location(node), {}};
    for (const auto& predicate : node.predicates)
      result.predicates.push_back(identifier(predicate));
    return result;
  }

  ast::Item operator()(const x3ast::FactsBlock& node) const {
    ast::Facts result{location(node), {}, std::nullopt};
    for (const auto& a : node.atoms) result.atoms.push_back(ground_atom(a));
    return result;
  }

  ast::Item operator()(const x3ast::FactsInclude& node) const {
    return ast::Facts{location(node), {}, include_ref(node.path)};
  }

  ast::Item operator()(const x3ast::KbBlock& node) const {
    return ast::KnowledgeBase{location(node), prolog(node.code), std::nullopt};
  }

  ast::Item operator()(const x3ast::KbInclude& node) const {
    return ast::KnowledgeBase{location(node), {}, include_ref(node.path)};
  }

  ast::Item operator()(const x3ast::Constraint& node) const {
    return ast::Constraint{location(node), identifier(node.name), prolog(node.goal)};
  }

  ast::Item operator()(const x3ast::ActionDef& node) const {
    ast::Action result{location(node), identifier(node.name), {}, std::nullopt, {},
                       std::nullopt,   std::nullopt};
    for (const auto& p : node.parameters) result.parameters.push_back(param(p));
    if (node.precondition) result.precondition = prolog(*node.precondition);
    if (const auto* outcomes = boost::get<std::vector<x3ast::Outcome>>(&node.effects.get())) {
      for (const auto& o : *outcomes) {
        result.outcomes.push_back(outcome(o));
      }
    } else {
      result.outcome_generator = prolog(boost::get<x3ast::Prolog>(node.effects.get()));
    }
    return result;
  }

  ast::Item operator()(const x3ast::RewardWhen& node) const {
    return ast::Reward{location(node), number(node.value), prolog(node.condition), std::nullopt};
  }

  ast::Item operator()(const x3ast::RewardOn& node) const {
    ast::Reward result{location(node), number(node.value), std::nullopt, atom(node.action)};
    if (node.condition) result.condition = prolog(*node.condition);
    return result;
  }

  ast::Item operator()(const x3ast::Goal& node) const {
    if (node.terminal) return ast::Terminal{location(node), prolog(node.condition)};
    return ast::Goal{location(node), prolog(node.condition)};
  }

  ast::Item operator()(const x3ast::InitUniform& node) const {
    ast::Initial result{location(node), true, atoms(node.templates), std::nullopt, {}};
    if (node.where) result.where = prolog(*node.where);
    return result;
  }

  ast::Item operator()(const x3ast::InitExplicit& node) const {
    ast::Initial result{location(node), false, {}, std::nullopt, {}};
    for (const auto& state : node.states) {
      result.states.push_back({location(state), number(state.probability), atoms(state.atoms)});
    }
    return result;
  }

  ast::Item operator()(const x3ast::Discount& node) const {
    return ast::Discount{location(node), number(node.value)};
  }

  ast::Item operator()(const x3ast::Horizon& node) const {
    std::string_view spelling = node.value.text;
    if (!spelling.empty() && spelling.front() == '+') spelling.remove_prefix(1);
    std::int64_t value = 0;
    auto const [end, error] =
        std::from_chars(spelling.data(), spelling.data() + spelling.size(), value);
    if (error != std::errc() || end != spelling.data() + spelling.size()) {
      source_.fail(offset(node.value), "integer out of range: " + node.value.text);
    }
    return ast::Horizon{location(node), value, node.value.text};
  }

  ast::Item operator()(const x3ast::Parameter& node) const {
    return ast::Parameter{location(node), identifier(node.name), identifier(node.type),
                          identifier(node.default_value)};
  }

 private:
  std::size_t offset(const x3::position_tagged& node) const {
    // position_of throws std::out_of_range for an untagged node (a bug of the grammar).
    return static_cast<std::size_t>(handler_.position_of(node).begin() - source_.text().begin());
  }

  const Source& source_;
  const parser::error_handler_type& handler_;
};

/// The offset to report for an expectation failure at `where`: the next token after blanks and
/// comments, or, when only blanks follow, the end of the last token.
std::size_t offending_offset(const Source& source, iterator_type where) {
  const std::string& text = source.text();
  iterator_type i = where;
  try {
    while (i != text.end() && x3::parse(i, text.end(), parser::skipper())) {
    }
  } catch (const x3::expectation_failure<iterator_type>&) {
    i = where;  // an unterminated comment: report where it starts
  }
  if (i == text.end()) {
    i = where;
    while (i != text.begin() && (i[-1] == ' ' || i[-1] == '\t' || i[-1] == '\n' || i[-1] == '\r')) {
      --i;
    }
  }
  return static_cast<std::size_t>(i - text.begin());
}

/// Runs an entry rule over the whole source; throws SyntaxError at the first failure.
template <typename Rule, typename Attribute>
void run(const Source& source, const Rule& rule, Attribute& attribute,
         parser::error_handler_type& handler) {
  const std::string& text = source.text();
  parser::Failure failure;
  std::size_t depth = 0;
  auto const grammar =
      x3::with<x3::error_handler_tag>(std::ref(handler))[x3::with<parser::failure_tag>(
          std::ref(failure))[x3::with<parser::depth_tag>(std::ref(depth))[rule]]];
  iterator_type first = text.begin();
  bool ok = false;
  try {
    ok = x3::phrase_parse(first, text.end(), grammar, parser::skipper(), attribute);
  } catch (const x3::expectation_failure<iterator_type>& x) {  // thrown outside the entry rule
    failure = {true, x.where(), x.which(),
               dynamic_cast<const parser::limit_failure*>(&x) != nullptr};
  }
  if (failure.failed) {
    source.fail(offending_offset(source, failure.where),
                failure.is_message ? failure.which : "expected " + failure.which);
  }
  if (!ok || first != text.end()) {  // cannot happen with `*(!eoi > x)`; kept as a safety net
    source.fail(offending_offset(source, first), std::string("expected ") + rule.name);
  }
}

}  // namespace

ast::File parse_source(const Source& source) {
  std::ostringstream unused_output;
  parser::error_handler_type handler(source.text().begin(), source.text().end(), unused_output,
                                     source.name());
  std::vector<x3ast::Item> items;
  run(source, parser::file(), items, handler);

  const Converter convert(source, handler);
  ast::File file{source.name(), {}};
  file.items.reserve(items.size());
  for (const auto& item : items) {
    file.items.push_back(boost::apply_visitor(convert, item.get()));
  }
  return file;
}

std::vector<ast::GroundAtom> parse_facts_source(const Source& source) {
  std::ostringstream unused_output;
  parser::error_handler_type handler(source.text().begin(), source.text().end(), unused_output,
                                     source.name());
  std::vector<x3ast::GroundAtom> atoms;
  run(source, parser::facts_file(), atoms, handler);

  const Converter convert(source, handler);
  std::vector<ast::GroundAtom> result;
  result.reserve(atoms.size());
  for (const auto& a : atoms) result.push_back(convert.ground_atom(a));
  return result;
}

}  // namespace rmdp::dsl::detail
