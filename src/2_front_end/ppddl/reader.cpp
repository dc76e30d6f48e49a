// The reader: gives the S-expression tree its PPDDL meaning (the IPPC-2006 fragment), reporting
// "expected ..." at the offending element, and naming what the fragment leaves out.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <string>
#include <system_error>

#include "detail/model.hpp"
#include "detail/numbers.hpp"

namespace rmdp::ppddl::detail {

std::string lower(const std::string& text) {
  std::string out = text;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

namespace {

bool is_name(const std::string& t) {
  if (t.empty() || !std::isalpha(static_cast<unsigned char>(t[0]))) return false;
  return std::all_of(t.begin(), t.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
}

bool is_variable(const std::string& t) {
  return t.size() > 1 && t[0] == '?' && is_name(t.substr(1));
}

// Requirements the fragment covers (:fluents and :action-costs for (reward) and (total-cost)
// only, which the reader checks where functions are declared and used).
const std::set<std::string> supported_requirements = {":strips",
                                                      ":typing",
                                                      ":negative-preconditions",
                                                      ":equality",
                                                      ":disjunctive-preconditions",
                                                      ":existential-preconditions",
                                                      ":universal-preconditions",
                                                      ":quantified-preconditions",
                                                      ":conditional-effects",
                                                      ":probabilistic-effects",
                                                      ":rewards",
                                                      ":adl",
                                                      ":fluents",
                                                      ":action-costs"};

const std::set<std::string> unsupported_requirements = {
    ":numeric-fluents",        ":object-fluents",       ":durative-actions",
    ":duration-inequalities",  ":continuous-effects",   ":derived-predicates",
    ":timed-initial-literals", ":preferences",          ":constraints",
    ":non-deterministic",      ":partial-observability"};

/// The elements of one list, read left to right.
class Cursor {
 public:
  Cursor(const Node& list, const Sources& sources) : list_(list), sources_(sources) {}

  bool done() const { return i_ >= list_.children.size(); }
  const Node& peek() const { return list_.children[i_]; }
  /// The next element; at the list's end, an error "expected WHAT" at its ')'.
  const Node& next(const std::string& what) {
    if (done()) sources_.fail(list_.close, "expected " + what);
    return list_.children[i_++];
  }
  /// An error "expected ')'" at the first element left.
  void finish() const {
    if (!done()) sources_.fail(peek().location, "expected ')'");
  }

 private:
  const Node& list_;
  const Sources& sources_;
  std::size_t i_ = 0;
};

class Reader {
 public:
  explicit Reader(const Sources& sources) : sources_(sources) {}

  void definition(const Node& node, Definitions& out) {
    Cursor c(node, sources_);
    const Node& head = c.next("'define'");
    if (head.is_list || lower(head.text) != "define") fail(head, "expected 'define'");
    const Node& kind = c.next("'(domain NAME)' or '(problem NAME)'");
    const std::string k = kind.is_list && !kind.children.empty() && !kind.children[0].is_list
                              ? lower(kind.children[0].text)
                              : "";
    if (k != "domain" && k != "problem") fail(kind, "expected '(domain NAME)' or '(problem NAME)'");
    Cursor kc(kind, sources_);
    kc.next("");
    const Name name = this->name(kc.next("a name"), "a name");
    kc.finish();
    if (k == "domain") {
      DomainDef d;
      d.name = name;
      d.location = node.location;
      while (!c.done()) domain_item(c.next(""), d);
      out.domains.push_back(std::move(d));
    } else {
      ProblemDef p;
      p.name = name;
      p.location = node.location;
      while (!c.done()) problem_item(c.next(""), p);
      out.problems.push_back(std::move(p));
    }
  }

 private:
  [[noreturn]] void fail(const Node& at, const std::string& message) const {
    sources_.fail(at.location, message);
  }

  Name name(const Node& node, const std::string& what) const {
    if (node.is_list || !is_name(node.text)) fail(node, "expected " + what);
    return {lower(node.text), node.text, node.location};
  }

  /// The keyword that starts an item `(:kw ...)`, lower case.
  std::string head_keyword(const Node& item, const std::string& what) const {
    if (!item.is_list) fail(item, "expected " + what);
    if (item.children.empty() || item.children[0].is_list) {
      sources_.fail(item.children.empty() ? item.close : item.children[0].location,
                    "expected " + what);
    }
    return lower(item.children[0].text);
  }

  void requirements(Cursor& c) const {
    while (!c.done()) {
      const Node& r = c.next("");
      const std::string key = r.is_list ? "" : lower(r.text);
      if (supported_requirements.contains(key)) continue;
      if (unsupported_requirements.contains(key))
        fail(r, "unsupported requirement '" + r.text + "'");
      fail(r, r.is_list || key.empty() || key[0] != ':' ? "expected a requirement (':strips', ...)"
                                                        : "unknown requirement '" + r.text + "'");
    }
  }

  TypeRef type_ref(const Node& node) const {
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
  std::vector<Typed> typed_list(Cursor& c, bool variables) const {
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

  std::vector<Typed> typed_list_node(const Node& node, bool variables) const {
    if (!node.is_list) fail(node, "expected '('");
    Cursor c(node, sources_);
    return typed_list(c, variables);
  }

  Term term(const Node& n) const {
    if (!n.is_list && is_variable(n.text)) {
      const std::string bare = n.text.substr(1);
      return {true, {lower(bare), bare, n.location}};
    }
    if (n.is_list) fail(n, "expected a variable or an object (a function term is not supported)");
    return {false, name(n, "a variable or an object")};
  }

  Atom atom(const Node& list) const {
    Cursor c(list, sources_);
    Atom a;
    a.location = list.location;
    a.predicate = name(c.next("a predicate"), "a predicate");
    while (!c.done()) a.arguments.push_back(term(c.next("")));
    return a;
  }

  dsl::ast::Number number(const Node& n, const std::string& what) const {
    if (!n.is_list) {
      if (auto value = parse_number(n.text))
        return {*value, dsl_spelling(n.text, *value), n.location};
    }
    if (n.is_list) fail(n, "unsupported construct: a numeric expression (only numbers)");
    fail(n, "expected " + what);
  }

  Formula formula(const Node& node) const {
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

  Effect reward_effect(const Node& node, const std::string& op) const {
    Cursor c(node, sources_);
    c.next("");
    Effect e;
    e.kind = Effect::Kind::reward;
    e.location = node.location;
    const Node& fluent = c.next("'(reward)' or '(total-cost)'");
    const std::string f =
        fluent.is_list && fluent.children.size() == 1 && !fluent.children[0].is_list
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

  Effect effect(const Node& node) const {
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

  void action(const Node& item, DomainDef& d) const {
    Cursor c(item, sources_);
    c.next("");
    Action a;
    a.location = item.location;
    a.name = name(c.next("an action name"), "an action name");
    while (!c.done()) {
      const Node& k = c.next("");
      const std::string key = k.is_list ? "" : lower(k.text);
      if (key == ":parameters") {
        a.parameters = typed_list_node(c.next("'(' and parameters"), true);
      } else if (key == ":precondition") {
        a.precondition = formula(c.next("a formula"));
      } else if (key == ":effect") {
        a.effect = effect(c.next("an effect"));
      } else {
        fail(k, "expected ':parameters', ':precondition', ':effect' or ')'");
      }
    }
    d.actions.push_back(std::move(a));
  }

  void domain_item(const Node& item, DomainDef& d) const {
    const std::string k =
        head_keyword(item, "a domain item '(:requirements ...)', '(:action ...)', ...");
    Cursor c(item, sources_);
    c.next("");
    if (k == ":requirements") {
      requirements(c);
    } else if (k == ":types") {
      for (Typed& t : typed_list(c, false)) d.types.push_back(std::move(t));
    } else if (k == ":constants") {
      for (Typed& t : typed_list(c, false)) d.constants.push_back(std::move(t));
    } else if (k == ":predicates") {
      while (!c.done()) {
        const Node& p = c.next("");
        if (!p.is_list) fail(p, "expected '(' and a predicate");
        Cursor pc(p, sources_);
        Predicate pred;
        pred.location = p.location;
        pred.name = name(pc.next("a predicate name"), "a predicate name");
        pred.parameters = typed_list(pc, true);
        d.predicates.push_back(std::move(pred));
      }
    } else if (k == ":functions") {
      while (!c.done()) {
        const Node& f = c.next("");
        if (!f.is_list && f.text == "-") {  // `- number` after a function
          const Node& t = c.next("a type");
          if (t.is_list || lower(t.text) != "number") fail(t, "expected 'number'");
          continue;
        }
        if (!f.is_list || f.children.empty()) fail(f, "expected '(' and a function");
        const Name fn = name(f.children[0], "a function name");
        if ((fn.key != "reward" && fn.key != "total-cost") || f.children.size() != 1)
          fail(f.children[0], "unsupported construct: the function '" + fn.spelling +
                                  "' (only (reward) and (total-cost))");
        d.functions.push_back(fn);
      }
    } else if (k == ":action") {
      action(item, d);
    } else if (k == ":derived" || k == ":durative-action" || k == ":constraints" ||
               k == ":timeless" || k == ":axiom") {
      fail(item.children[0], "unsupported construct '" + item.children[0].text + "'");
    } else {
      fail(item.children[0],
           "expected a domain item (':requirements', ':types', ':constants', "
           "':predicates', ':functions', ':action')");
    }
  }

  void metric(Cursor& c, ProblemDef& p, const Node& item) const {
    Metric m;
    m.location = item.location;
    const Node& dir = c.next("'maximize' or 'minimize'");
    const std::string d = dir.is_list ? "" : lower(dir.text);
    if (d != "maximize" && d != "minimize") fail(dir, "expected 'maximize' or 'minimize'");
    m.maximize = d == "maximize";
    const Node& f = c.next("'(reward)' or '(total-cost)'");
    const std::string fk = f.is_list && f.children.size() == 1 && !f.children[0].is_list
                               ? lower(f.children[0].text)
                               : "";
    if (fk != "reward" && fk != "total-cost")
      fail(f, "unsupported construct: a metric other than (reward) or (total-cost)");
    m.total_cost = fk == "total-cost";
    c.finish();
    if (m.maximize == m.total_cost)
      fail(dir, "unsupported construct: the metric '" + dir.text + " (" + f.children[0].text +
                    ")' (only maximize (reward) and minimize (total-cost))");
    p.metric = m;
  }

  void init(Cursor& c, ProblemDef& p) const {
    while (!c.done()) {
      const Node& a = c.next("");
      if (!a.is_list || a.children.empty() || a.children[0].is_list)
        fail(a, "expected an atom '(predicate ...)'");
      const std::string k = lower(a.children[0].text);
      if (k == "=") {  // (= (reward) 0): the value of the reward fluent, which changes nothing
        Cursor ac(a, sources_);
        ac.next("");
        const Node& f = ac.next("'(reward)' or '(total-cost)'");
        const std::string fk = f.is_list && f.children.size() == 1 && !f.children[0].is_list
                                   ? lower(f.children[0].text)
                                   : "";
        if (fk != "reward" && fk != "total-cost")
          fail(f,
               "unsupported construct: a numeric fluent in (:init) other than (reward) and "
               "(total-cost)");
        number(ac.next("a number"), "a number");
        ac.finish();
        continue;
      }
      if (k == "not")
        fail(a.children[0],
             "unsupported construct: a negative initial atom "
             "(atoms not listed are false)");
      if (k == "probabilistic" || k == "and" || k == "oneof")
        fail(a.children[0], "unsupported construct: '" + a.children[0].text +
                                "' in (:init) (the initial state is the listed atoms)");
      p.init.push_back(atom(a));
    }
  }

  void problem_item(const Node& item, ProblemDef& p) const {
    const std::string k = head_keyword(item, "a problem item '(:domain ...)', '(:init ...)', ...");
    Cursor c(item, sources_);
    c.next("");
    if (k == ":domain") {
      p.domain = name(c.next("a domain name"), "a domain name");
      c.finish();
    } else if (k == ":requirements") {
      requirements(c);
    } else if (k == ":objects") {
      for (Typed& t : typed_list(c, false)) p.objects.push_back(std::move(t));
    } else if (k == ":init") {
      init(c, p);
    } else if (k == ":goal") {
      p.goal = formula(c.next("a formula"));
      c.finish();
    } else if (k == ":goal-reward") {
      p.goal_reward = number(c.next("a number"), "a number");
      p.goal_reward_location = item.location;
      c.finish();
    } else if (k == ":metric") {
      metric(c, p, item);
    } else if (k == ":constraints" || k == ":length") {
      fail(item.children[0], "unsupported construct '" + item.children[0].text + "'");
    } else {
      fail(item.children[0],
           "expected a problem item (':domain', ':requirements', ':objects', "
           "':init', ':goal', ':goal-reward', ':metric')");
    }
  }

  const Sources& sources_;
};

}  // namespace

void read(const std::vector<Node>& nodes, const Sources& sources, Definitions& out) {
  Reader reader(sources);
  for (const Node& node : nodes) reader.definition(node, out);
}

}  // namespace rmdp::ppddl::detail
