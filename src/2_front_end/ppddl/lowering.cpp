// The lowering of a PPDDL domain and problem into the DSL's syntax tree; docs/ppddl.md lists its
// decisions. Every generated node is located at the PPDDL construct it comes from, so that the
// checker's and compiler's errors name the .pddl file.

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "detail/lowering.hpp"
#include "detail/numbers.hpp"

namespace rmdp::ppddl::detail {

namespace ast = dsl::ast;

namespace {

/// An effect's statements with its conjunctions flattened, by kind.
struct Flat {
  std::vector<const Effect*> adds, dels, rewards, others;
};

void flatten(const Effect& e, Flat& out) {
  switch (e.kind) {
    case Effect::Kind::conjunction:
      for (const Effect& c : e.children) flatten(c, out);
      break;
    case Effect::Kind::add:
      out.adds.push_back(&e);
      break;
    case Effect::Kind::del:
      out.dels.push_back(&e);
      break;
    case Effect::Kind::reward:
      out.rewards.push_back(&e);
      break;
    default:
      out.others.push_back(&e);
  }
}

void collect_fluents(const Effect& e, std::set<std::string>& out) {
  if (e.kind == Effect::Kind::add || e.kind == Effect::Kind::del) out.insert(e.atom.predicate.key);
  for (const Effect& c : e.children) collect_fluents(c, out);
}

/// The reward of an increase or decrease: (total-cost) is a cost, so its increase is negated.
ast::Number reward_value(const Effect& r) {
  ast::Number n = r.amount;
  if (r.total_cost) {
    n.value = -n.value;
    n.spelling = negated_spelling(n.spelling);
  }
  return n;
}

ast::Number one(const SourceLocation& at) {
  return {1.0, "1", at};
}

class Lowering {
 public:
  Lowering(const DomainDef& d, const ProblemDef& p, const Sources& sources,
           const LoweringSettings& settings)
      : d_(d), p_(p), names_(sources), settings_(settings) {}

  ast::File run(const std::string& file_name) {
    declare_types();
    declare_predicates();
    for (const Action& a : d_.actions) names_.claim(a.name, "action");
    declare_objects();
    for (const Action& a : d_.actions) action(a);
    initial_state();
    goal_and_terminal();

    ast::File file{file_name, {}};
    file.items.push_back(ast::Domain{d_.location, {dsl_name(d_.name.key), d_.name.location}});
    for (const auto& [type, at] : names_.type_order) {
      ast::TypeDecl t{at, {type, at}, {}};
      for (const std::string& s : supertypes_of(type)) t.supertypes.push_back({s, at});
      file.items.push_back(std::move(t));
    }
    for (auto& part : {&constants_, &predicates_, &facts_, &actions_, &rewards_, &goal_})
      for (ast::Item& item : *part) file.items.push_back(std::move(item));
    const SourceLocation& at = p_.location;
    const double discount = settings_.discount.value_or(default_discount);
    file.items.push_back(ast::Discount{at, {discount, exact_spelling(discount), at}});
    const std::size_t horizon = settings_.horizon.value_or(default_horizon);
    file.items.push_back(
        ast::Horizon{at, static_cast<std::int64_t>(horizon), std::to_string(horizon)});
    return file;
  }

 private:
  std::vector<std::string> supertypes_of(const std::string& type) const {
    if (type == "object") return {};
    auto it = names_.supertypes.find(type);
    std::vector<std::string> out;
    if (it != names_.supertypes.end())
      for (const std::string& s : it->second)
        if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    // `object` is every type's ancestor: named only when there is no other supertype.
    if (out.size() > 1) std::erase(out, std::string("object"));
    if (out.empty()) out.push_back("object");
    return out;
  }

  void declare_types() {
    names_.claim({"object", "object", d_.location}, "type");
    names_.types["object"] = "object";
    names_.type_order.emplace_back("object", d_.location);
    for (const Typed& t : d_.types) {
      if (t.name.key == "object") {
        if (!t.type.members.empty() &&
            !(t.type.members.size() == 1 && t.type.members[0].key == "object"))
          names_.fail(t.name.location, "the type 'object' cannot have a supertype");
        continue;
      }
      if (names_.types.contains(t.name.key)) continue;  // declared again: more supertypes
      names_.types[t.name.key] = names_.claim(t.name, "type");
      names_.type_order.emplace_back(names_.types[t.name.key], t.name.location);
    }
    // A supertype named only after '-' is a type too, under object (as planners read
    // `(:types car truck - vehicle)`).
    for (const Typed& t : d_.types)
      for (const Name& m : t.type.members)
        if (!names_.types.contains(m.key)) {
          names_.types[m.key] = names_.claim(m, "type");
          names_.type_order.emplace_back(names_.types[m.key], m.location);
        }
    // `t - (either a b)` in :types makes t a subtype of a and of b (mdpsim's reading).
    for (const Typed& t : d_.types) {
      if (t.name.key == "object") continue;
      auto& supers = names_.supertypes[names_.types[t.name.key]];
      for (const Name& m : t.type.members) supers.push_back(names_.types[m.key]);
    }
  }

  void declare_predicates() {
    std::set<std::string> fluents;
    for (const Action& a : d_.actions)
      if (a.effect) collect_fluents(*a.effect, fluents);
    for (const Predicate& p : d_.predicates) {
      Names::Predicate lowered{names_.claim(p.name, "predicate"), {}, fluents.contains(p.name.key)};
      ast::Signature s{p.location, {lowered.name, p.name.location}, {}};
      for (const Typed& v : p.parameters) {
        lowered.argument_types.push_back(names_.type(v.type));
        s.argument_types.push_back({lowered.argument_types.back(),
                                    v.type.members.empty() ? v.name.location : v.type.location});
      }
      const auto kind = lowered.fluent ? ast::PredicateKind::fluent : ast::PredicateKind::static_;
      predicates_.push_back(ast::PredicateDecl{p.location, kind, {std::move(s)}});
      names_.predicates.emplace(p.name.key, std::move(lowered));
    }
  }

  void declare_objects() {
    ast::Constants block{d_.location, {}};
    std::map<std::string, std::size_t> group_of;  // DSL type -> index in block.groups
    std::map<std::string, std::pair<std::string, SourceLocation>> declared;  // key -> type, where
    auto add = [&](const Typed& o) {
      if (o.type.either)
        names_.fail(o.type.location,
                    "unsupported construct: an object of an 'either' type (give it one type)");
      const std::string type = names_.type(o.type);
      auto [it, fresh] = declared.emplace(o.name.key, std::make_pair(type, o.name.location));
      if (!fresh) {
        if (it->second.first == type) return;  // in (:constants) and (:objects) alike
        names_.fail(o.name.location,
                    "the object '" + o.name.spelling + "' is declared again with another type");
      }
      const std::string name = names_.claim(o.name, "object");
      names_.objects[o.name.key] = name;
      auto [g, new_group] = group_of.emplace(type, block.groups.size());
      if (new_group) {
        const SourceLocation& type_at = o.type.members.empty() ? o.name.location : o.type.location;
        block.groups.push_back({o.name.location, {}, {type, type_at}});
      }
      block.groups[g->second].items.push_back(
          {o.name.location, {name, o.name.location}, std::nullopt});
    };
    for (const Typed& o : d_.constants) add(o);
    for (const Typed& o : p_.objects) add(o);
    if (!block.groups.empty()) constants_.push_back(std::move(block));
  }

  void check_probabilities(const Effect& p) const {
    double total = 0.0;
    for (const ast::Number& n : p.probabilities) {
      if (!(n.value >= 0.0 && n.value <= 1.0))
        names_.fail(n.location, "probability " + n.spelling + " is not in [0, 1]");
      total += n.value;
    }
    if (total > 1.0 + 1e-9)
      names_.fail(p.location, "the probabilities of 'probabilistic' sum to " +
                                  rounded_spelling(total) + ", more than 1");
  }

  std::vector<ast::Atom> atoms(const std::vector<const Effect*>& effects, const Scope& scope) {
    std::vector<ast::Atom> out;
    for (const Effect* e : effects) out.push_back(dsl_atom(e->atom, names_, scope));
    return out;
  }

  /// The DSL statements of a nested effect block.
  std::vector<ast::Effect> block(const Effect& e, Scope& scope) {
    Flat f;
    flatten(e, f);
    std::vector<ast::Effect> out;
    if (!f.adds.empty())
      out.push_back({ast::AddEffect{f.adds.front()->location, atoms(f.adds, scope)}});
    if (!f.dels.empty())
      out.push_back({ast::DelEffect{f.dels.front()->location, atoms(f.dels, scope)}});
    for (const Effect* r : f.rewards)
      out.push_back({ast::RewardEffect{r->location, reward_value(*r)}});
    for (const Effect* o : f.others) out.push_back(statement(*o, scope));
    return out;
  }

  ast::Effect statement(const Effect& e, Scope& scope) {
    switch (e.kind) {
      case Effect::Kind::when: {
        const Formula& c = e.condition.front();
        ast::SourceText condition{prolog(c, names_, scope), c.location};
        return {
            ast::WhenEffect{e.location, std::move(condition), block(e.children.front(), scope)}};
      }
      case Effect::Kind::forall: {
        ast::ForallEffect out{e.location, {}, {}};
        for (const Typed& v : e.variables) {
          const std::string type = names_.type(v.type);
          out.variables.push_back(
              {v.name.location,
               {scope.bind(v.name), v.name.location},
               {type, v.type.members.empty() ? v.name.location : v.type.location}});
        }
        out.effects = block(e.children.front(), scope);
        scope.pop(e.variables.size());
        return {std::move(out)};
      }
      default: {  // probabilistic
        check_probabilities(e);
        ast::ProbabilisticEffect out{e.location, {}};
        for (std::size_t i = 0; i < e.children.size(); ++i)
          out.branches.push_back(
              {e.probabilities[i].location, e.probabilities[i], block(e.children[i], scope)});
        return {std::move(out)};
      }
    }
  }

  /// A probabilistic whose branches hold only atoms and rewards: one listed outcome per branch.
  static bool listable(const Effect& p) {
    return std::all_of(p.children.begin(), p.children.end(), [](const Effect& b) {
      Flat f;
      flatten(b, f);
      return f.others.empty();
    });
  }

  void outcomes(const Action& a, ast::Action& out, Scope& scope) {
    const SourceLocation at = a.effect ? a.effect->location : a.location;
    Flat top;
    if (a.effect) flatten(*a.effect, top);
    const std::string action = dsl_name(a.name.key);
    // An unconditional reward of the action: `reward v on a;` (every ground action of a).
    for (const Effect* r : top.rewards)
      rewards_.push_back(ast::Reward{r->location, reward_value(*r), std::nullopt,
                                     ast::Atom{r->location, {action, a.name.location}, {}}});
    const std::vector<ast::Atom> add = atoms(top.adds, scope), del = atoms(top.dels, scope);
    if (top.others.size() == 1 && top.others[0]->kind == Effect::Kind::probabilistic &&
        listable(*top.others[0])) {
      const Effect& p = *top.others[0];
      check_probabilities(p);
      double total = 0.0;
      for (std::size_t i = 0; i < p.children.size(); ++i) {
        Flat f;
        flatten(p.children[i], f);
        ast::Outcome o{p.children[i].location, p.probabilities[i], add, del, {}};
        for (ast::Atom& x : atoms(f.adds, scope)) o.add.push_back(std::move(x));
        for (ast::Atom& x : atoms(f.dels, scope)) o.del.push_back(std::move(x));
        for (const Effect* r : f.rewards)
          o.effects.push_back({ast::RewardEffect{r->location, reward_value(*r)}});
        out.outcomes.push_back(std::move(o));
        total += p.probabilities[i].value;
      }
      if (1.0 - total > 1e-9) {  // the implicit remainder: nothing but the top-level effects
        const std::string spelling = rounded_spelling(1.0 - total);
        out.outcomes.push_back(
            {p.location, {*parse_number(spelling), spelling, p.location}, add, del, {}});
      }
      return;
    }
    ast::Outcome o{at, one(at), add, del, {}};
    for (const Effect* e : top.others) o.effects.push_back(statement(*e, scope));
    out.outcomes.push_back(std::move(o));
  }

  void action(const Action& a) {
    Scope scope;
    ast::Action out{
        a.location,  {dsl_name(a.name.key), a.name.location}, {}, std::nullopt, {}, std::nullopt,
        std::nullopt};
    std::vector<Guard> guards;
    for (const Typed& v : a.parameters) {
      if (scope.find(v.name.key))
        names_.fail(v.name.location, "a second parameter '?" + v.name.spelling + "'");
      const std::string type = names_.type(v.type);
      const std::string variable = scope.bind(v.name);
      guards.push_back({variable, type_guard(type, variable)});
      out.parameters.push_back(
          {v.name.location,
           {variable, v.name.location},
           {type, v.type.members.empty() ? v.name.location : v.type.location}});
    }
    const Formula* pre = a.precondition ? &*a.precondition : nullptr;
    if (pre && pre->kind == Formula::Kind::conjunction && pre->children.empty()) pre = nullptr;
    // Both texts bind the precondition's quantified variables in the same order, to the same
    // names; the guarded one is what is compiled, the other what `rmdp translate` writes.
    if (!guards.empty()) {
      Scope same = scope;
      out.guarded_precondition =
          ast::SourceText{guarded(guards, pre, names_, same), pre ? pre->location : a.location};
    }
    if (pre) out.precondition = ast::SourceText{prolog(*pre, names_, scope), pre->location};
    outcomes(a, out, scope);
    actions_.push_back(std::move(out));
  }

  void initial_state() {
    ast::Facts facts{p_.location, {}, std::nullopt};
    ast::WeightedState state{p_.location, one(p_.location), {}};
    std::set<std::string> seen;
    const Scope none;
    for (const Atom& a : p_.init) {
      for (const Term& t : a.arguments)
        if (t.variable) names_.fail(t.name.location, "expected an object, not a variable");
      const Names::Predicate& p = names_.predicate(a);
      if (!seen.insert(prolog(a, names_, none)).second) continue;
      if (p.fluent) {
        state.atoms.push_back(dsl_atom(a, names_, none));
      } else {
        ast::GroundAtom g{a.location, {p.name, a.predicate.location}, {}};
        for (const Term& t : a.arguments)
          g.arguments.push_back({names_.object(t.name), t.name.location});
        facts.atoms.push_back(std::move(g));
      }
    }
    if (!facts.atoms.empty()) facts_.push_back(std::move(facts));
    initial_ = ast::Initial{p_.location, false, {}, std::nullopt, {std::move(state)}};
  }

  /// A state that is not a goal and where no action is allowed is a dead end: terminal, so
  /// that the model accepts it. Not needed when an action without parameters is always allowed.
  std::optional<std::string> dead_end(const std::string& goal) {
    std::vector<std::string> allowed;
    for (const Action& a : d_.actions) {
      Scope scope;
      std::vector<Guard> guards;
      for (const Typed& v : a.parameters) {
        const std::string variable = scope.bind(v.name);
        guards.push_back({variable, type_guard(names_.type(v.type), variable)});
      }
      const std::string text =
          guarded(guards, a.precondition ? &*a.precondition : nullptr, names_, scope);
      if (text == "true") return std::nullopt;
      allowed.push_back(text);
    }
    std::string any;
    for (std::size_t i = 0; i < allowed.size(); ++i) any += (i ? " ; " : "") + allowed[i];
    return "\\+ (" + goal + "), \\+ (" + (any.empty() ? "fail" : any) + ")";
  }

  void goal_and_terminal() {
    Scope scope;
    const SourceLocation at = p_.goal ? p_.goal->location : p_.location;
    const std::string goal = p_.goal ? prolog(*p_.goal, names_, scope) : "fail";
    if (p_.goal_reward)
      rewards_.push_back(ast::Reward{p_.goal_reward_location, *p_.goal_reward,
                                     ast::SourceText{goal, at}, std::nullopt});
    goal_.push_back(ast::Goal{at, {goal, at}});
    if (auto condition = dead_end(goal))
      goal_.push_back(ast::Terminal{d_.location, {*condition, d_.location}});
    goal_.push_back(std::move(initial_));
  }

  const DomainDef& d_;
  const ProblemDef& p_;
  Names names_;
  const LoweringSettings& settings_;
  std::vector<ast::Item> constants_, predicates_, facts_, actions_, rewards_, goal_;
  ast::Initial initial_;
};

}  // namespace

ast::File lower(const DomainDef& domain, const ProblemDef& problem, const Sources& sources,
                const std::string& file_name, const LoweringSettings& settings) {
  return Lowering(domain, problem, sources, settings).run(file_name);
}

}  // namespace rmdp::ppddl::detail
