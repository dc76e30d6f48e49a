// Names, typed lists, terms, formulas and effects read from the S-expression tree.

#include <algorithm>
#include <cctype>
#include <string>

#include "detail/expressions.hpp"
#include "detail/numbers.hpp"

namespace rmdp::ppddl::detail {

bool is_name(const std::string& t) {
  if (t.empty() || !std::isalpha(static_cast<unsigned char>(t[0]))) return false;
  return std::all_of(t.begin(), t.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

bool is_variable(const std::string& t) {
  return t.size() > 1 && t[0] == '?' && is_name(t.substr(1));
}

Name ExpressionReader::name(const Node& node, const std::string& what) const {
  if (node.is_list || !is_name(node.text)) fail(node, "expected " + what);
  return {lower(node.text), node.text, node.location};
}

TypeRef ExpressionReader::type_ref(const Node& node) const {
  TypeRef t;
  t.location = node.location;
  if (!node.is_list) {
    t.members.push_back(name(node, "a type"));
    return t;
  }
  Cursor c(node, sources_);
  const Node& head = c.next("'either'");
  if (head.is_list || lower(head.text) != "either") fail(head, "expected 'either'");
  t.either = true;
  t.members.push_back(name(c.next("a type"), "a type"));
  while (!c.done()) t.members.push_back(name(c.next(""), "a type or ')'"));
  return t;
}

/// `a b - t c - (either t1 t2) d`: names (variables when `variables`) with their types.
std::vector<Typed> ExpressionReader::typed_list(Cursor& c, bool variables) const {
  std::vector<Typed> out;
  std::size_t untyped = 0;  // elements of `out` still waiting for a type
  const char* what = variables ? "a variable" : "a name";
  while (!c.done()) {
    const Node& n = c.next("");
    if (!n.is_list && n.text == "-") {
      if (untyped == out.size()) fail(n, std::string("expected ") + what + " before '-'");
      const TypeRef t = type_ref(c.next("a type after '-'"));
      for (std::size_t i = untyped; i < out.size(); ++i) out[i].type = t;
      untyped = out.size();
      continue;
    }
    if (variables) {
      if (n.is_list || !is_variable(n.text)) fail(n, std::string("expected ") + what);
      const std::string bare = n.text.substr(1);
      out.push_back({{lower(bare), bare, n.location}, {}});
    } else {
      out.push_back({name(n, what), {}});
    }
  }
  return out;
}

std::vector<Typed> ExpressionReader::typed_list_node(const Node& node, bool variables) const {
  if (!node.is_list) fail(node, "expected '('");
  Cursor c(node, sources_);
  return typed_list(c, variables);
}

Term ExpressionReader::term(const Node& n) const {
  if (!n.is_list && is_variable(n.text)) {
    const std::string bare = n.text.substr(1);
    return {true, {lower(bare), bare, n.location}};
  }
  if (n.is_list) fail(n, "expected a variable or an object (a function term is not supported)");
  return {false, name(n, "a variable or an object")};
}

Atom ExpressionReader::atom(const Node& list) const {
  Cursor c(list, sources_);
  Atom a;
  a.location = list.location;
  a.predicate = name(c.next("a predicate"), "a predicate");
  while (!c.done()) a.arguments.push_back(term(c.next("")));
  return a;
}

dsl::ast::Number ExpressionReader::number(const Node& n, const std::string& what) const {
  if (!n.is_list) {
    if (auto value = parse_number(n.text))
      return {*value, dsl_spelling(n.text, *value), n.location};
  }
  if (n.is_list) fail(n, "unsupported construct: a numeric expression (only numbers)");
  fail(n, "expected " + what);
}

Formula ExpressionReader::formula(const Node& node) const {
  if (!node.is_list) fail(node, "expected a formula '(...)'");
  Formula f;
  f.location = node.location;
  if (node.children.empty()) {  // `()`: the empty conjunction
    f.kind = Formula::Kind::conjunction;
    return f;
  }
  const Node& head = node.children[0];
  const std::string k = head.is_list ? "" : lower(head.text);
  Cursor c(node, sources_);
  if (k == "and" || k == "or") {
    c.next("");
    f.kind = k == "and" ? Formula::Kind::conjunction : Formula::Kind::disjunction;
    while (!c.done()) f.children.push_back(formula(c.next("")));
  } else if (k == "not") {
    c.next("");
    f.kind = Formula::Kind::negation;
    f.children.push_back(formula(c.next("a formula")));
    c.finish();
  } else if (k == "imply") {
    c.next("");
    f.kind = Formula::Kind::implication;
    f.children.push_back(formula(c.next("a formula")));
    f.children.push_back(formula(c.next("a formula")));
    c.finish();
  } else if (k == "exists" || k == "forall") {
    c.next("");
    f.kind = k == "exists" ? Formula::Kind::exists : Formula::Kind::forall;
    f.variables = typed_list_node(c.next("'(' and variables"), true);
    f.children.push_back(formula(c.next("a formula")));
    c.finish();
  } else if (k == "=") {
    c.next("");
    f.kind = Formula::Kind::equal;
    f.terms.push_back(term(c.next("a variable or an object")));
    f.terms.push_back(term(c.next("a variable or an object")));
    c.finish();
  } else if (k == "<" || k == ">" || k == "<=" || k == ">=") {
    fail(head, "unsupported construct: the numeric comparison '" + head.text + "'");
  } else if (k == "when" || k == "probabilistic" || k == "oneof") {
    fail(head, "expected a formula, not an effect ('" + head.text + "')");
  } else {
    f.kind = Formula::Kind::atom;
    f.atom = atom(node);
  }
  return f;
}

Effect ExpressionReader::reward_effect(const Node& node, const std::string& op) const {
  Cursor c(node, sources_);
  c.next("");
  Effect e;
  e.kind = Effect::Kind::reward;
  e.location = node.location;
  const Node& fluent = c.next("'(reward)' or '(total-cost)'");
  const std::string f = fluent.is_list && fluent.children.size() == 1 && !fluent.children[0].is_list
                            ? lower(fluent.children[0].text)
                            : "";
  if (f != "reward" && f != "total-cost") {
    fail(fluent, fluent.is_list && !fluent.children.empty() && !fluent.children[0].is_list
                     ? "unsupported construct: the numeric fluent '" + fluent.children[0].text +
                           "' (only (reward) and (total-cost))"
                     : "expected '(reward)' or '(total-cost)'");
  }
  e.total_cost = f == "total-cost";
  e.amount = number(c.next("a number"), "a number");
  c.finish();
  if (op == "decrease") {
    e.amount.value = -e.amount.value;
    e.amount.spelling = negated_spelling(e.amount.spelling);
  }
  return e;
}

Effect ExpressionReader::effect(const Node& node) const {
  if (!node.is_list) fail(node, "expected an effect '(...)'");
  Effect e;
  e.location = node.location;
  if (node.children.empty()) {
    e.kind = Effect::Kind::conjunction;
    return e;
  }
  const Node& head = node.children[0];
  const std::string k = head.is_list ? "" : lower(head.text);
  Cursor c(node, sources_);
  if (k == "and") {
    c.next("");
    e.kind = Effect::Kind::conjunction;
    while (!c.done()) e.children.push_back(effect(c.next("")));
  } else if (k == "not") {
    c.next("");
    const Node& a = c.next("an atom");
    if (!a.is_list || a.children.empty() || a.children[0].is_list)
      fail(a, "expected an atom '(predicate ...)'");
    e.kind = Effect::Kind::del;
    e.atom = atom(a);
    c.finish();
  } else if (k == "when") {
    c.next("");
    e.kind = Effect::Kind::when;
    e.condition.push_back(formula(c.next("a condition")));
    e.children.push_back(effect(c.next("an effect")));
    c.finish();
  } else if (k == "forall") {
    c.next("");
    e.kind = Effect::Kind::forall;
    e.variables = typed_list_node(c.next("'(' and variables"), true);
    e.children.push_back(effect(c.next("an effect")));
    c.finish();
  } else if (k == "probabilistic") {
    c.next("");
    e.kind = Effect::Kind::probabilistic;
    while (!c.done()) {
      e.probabilities.push_back(number(c.next(""), "a probability"));
      e.children.push_back(effect(c.next("an effect after the probability")));
    }
  } else if (k == "increase" || k == "decrease") {
    return reward_effect(node, k);
  } else if (k == "assign" || k == "scale-up" || k == "scale-down" || k == "oneof") {
    fail(head, "unsupported construct: the effect '" + head.text + "'");
  } else {
    e.kind = Effect::Kind::add;
    e.atom = atom(node);
  }
  return e;
}

}  // namespace rmdp::ppddl::detail
