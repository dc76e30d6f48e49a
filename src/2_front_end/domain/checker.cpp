#include "checker.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "prolog_program.hpp"
#include "prolog_text.hpp"

namespace rmdp::domain {
namespace ast = dsl::ast;

[[noreturn]] void fail(const SourceLocation& at, const std::string& message) {
  throw DomainError(at, message);
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(12);
  out << x;
  return out.str();
}

namespace {

// The conditions of the `when` effects of a block and of the blocks it holds.
void add_conditions(const std::vector<EffectSchema>& effects,
                    std::vector<const SourceText*>& texts) {
  for (const EffectSchema& e : effects) {
    if (e.kind == EffectSchema::Kind::when) texts.push_back(&e.condition);
    add_conditions(e.effects, texts);
    for (const EffectBranch& b : e.branches) add_conditions(b.effects, texts);
  }
}

}  // namespace

Domain Checker::run() {
  d_.vocabulary = std::make_shared<model::Vocabulary>();
  declare_domain();
  declare_task_values();
  resolve_numbers();
  declare_types();
  declare_constants();
  declare_predicates();
  define_parameters();
  define_facts();
  define_knowledge_base();
  define_actions();
  define_rewards();
  define_goal_and_initial();
  define_terminals();
  define_discount_and_horizon();
  scan_prolog_texts();
  return std::move(d_);
}

void Checker::declare_domain() {
  std::optional<SourceLocation> first;
  each<ast::Domain>([&](const ast::Domain& x) {
    if (first)
      fail(x.location, "a second 'domain' declaration (the first is at " + where(*first) + ")");
    first = x.location;
    d_.name = x.name.name;
    d_.location = x.location;
  });
  if (!first) fail({file_.path, 1, 1}, "the file declares no 'domain NAME;'");
}

void Checker::claim_name(const ast::Identifier& id, const char* what) {
  auto [it, fresh] = names_.emplace(id.name, std::make_pair(std::string(what), id.location));
  if (!fresh)
    fail(id.location, "duplicate name '" + id.name + "': already declared as a " +
                          it->second.first + " at " + where(it->second.second));
}

TypeId Checker::type_of(const ast::Identifier& id) const {
  auto t = d_.vocabulary->find_type(id.name);
  if (!t) fail(id.location, "unknown type '" + id.name + "'");
  return *t;
}

ConstantId Checker::constant_of(const ast::Identifier& id) const {
  auto c = d_.vocabulary->find_constant(id.name);
  if (!c) fail(id.location, "unknown constant '" + id.name + "'");
  return *c;
}

void Checker::declare_types() {
  std::vector<const ast::TypeDecl*> pending;
  each<ast::TypeDecl>([&](const ast::TypeDecl& t) {
    claim_name(t.name, "type");
    for (std::size_t i = 0; i < t.supertypes.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (t.supertypes[j].name == t.supertypes[i].name)
          fail(t.supertypes[i].location, "'" + t.supertypes[i].name +
                                             "' is listed twice as a supertype of '" + t.name.name +
                                             "'");
    pending.push_back(&t);
  });
  // Supertypes may be declared in any order: add a type once all its supertypes exist. For a
  // single-parent hierarchy this gives the ids it always had.
  auto& v = *d_.vocabulary;
  const auto missing = [&](const ast::TypeDecl* t) -> const ast::Identifier* {
    for (const ast::Identifier& s : t->supertypes)
      if (!v.find_type(s.name)) return &s;
    return nullptr;
  };
  while (!pending.empty()) {
    const std::size_t before = pending.size();
    std::erase_if(pending, [&](const ast::TypeDecl* t) {
      if (missing(t)) return false;
      if (t->supertypes.empty()) {
        v.add_type(t->name.name);
        return true;
      }
      const TypeId id = v.add_type(t->name.name, *v.find_type(t->supertypes.front().name));
      for (std::size_t i = 1; i < t->supertypes.size(); ++i)
        v.add_supertype(id, *v.find_type(t->supertypes[i].name));
      return true;
    });
    if (pending.size() == before) fail_on_type_hierarchy(pending);
  }
}

void Checker::fail_on_type_hierarchy(const std::vector<const ast::TypeDecl*>& pending) const {
  const auto declared = [&](const std::string& name) {
    return std::any_of(pending.begin(), pending.end(),
                       [&](const ast::TypeDecl* u) { return u->name.name == name; });
  };
  // An undeclared supertype first: a cycle is only certain once every name is known.
  for (const ast::TypeDecl* t : pending)
    for (const ast::Identifier& s : t->supertypes)
      if (!d_.vocabulary->find_type(s.name) && !declared(s.name))
        fail(s.location, "unknown type '" + s.name + "'");
  // Every pending type waits for a pending supertype: following them from the first one must
  // come back to a type already visited, which lies on a cycle.
  const ast::TypeDecl* t = pending.front();
  std::vector<const ast::TypeDecl*> path;
  const ast::Identifier* edge = nullptr;
  while (std::find(path.begin(), path.end(), t) == path.end()) {
    path.push_back(t);
    edge = nullptr;
    for (const ast::Identifier& s : t->supertypes)
      if (!d_.vocabulary->find_type(s.name)) {
        edge = &s;
        break;
      }
    t = *std::find_if(pending.begin(), pending.end(),
                      [&](const ast::TypeDecl* u) { return u->name.name == edge->name; });
  }
  const ast::TypeDecl* on_cycle = t;
  for (const ast::Identifier& s : on_cycle->supertypes)
    if (!d_.vocabulary->find_type(s.name)) {
      edge = &s;
      break;
    }
  fail(edge->location, "the supertypes of '" + on_cycle->name.name + "' form a cycle");
}

void Checker::declare_constants() {
  each<ast::Constants>([&](const ast::Constants& block) {
    for (const ast::ConstantGroup& g : block.groups) {
      const TypeId type = type_of(g.type);
      for (const ast::ConstantItem& item : g.items)
        for (const std::string& name : constants_of_item(item)) {
          if (name.size() > 1 && name[0] == '0' &&
              name.find_first_not_of("0123456789") == std::string::npos)
            fail(item.location, "integer constant '" + name +
                                    "' has a leading zero (Prolog would read it as " +
                                    std::to_string(std::stoll(name)) + ")");
          if (d_.vocabulary->num_constants() >= max_constants)
            fail(item.location,
                 "more than " + std::to_string(max_constants) + " constants in the domain");
          claim_name({name, item.location}, "constant");
          d_.vocabulary->add_constant(name, type);
        }
    }
  });
}

std::vector<TypeId> Checker::types_of(const ast::Signature& s) const {
  std::vector<TypeId> types;
  for (const ast::Identifier& t : s.argument_types) types.push_back(type_of(t));
  return types;
}

PredicateId Checker::add_predicate(const ast::Signature& s, model::PredicateKind kind,
                                   StateRole role) {
  claim_name(s.name, kind == model::PredicateKind::action ? "action predicate" : "predicate");
  const PredicateId p = d_.vocabulary->add_predicate(s.name.name, kind, types_of(s));
  d_.role.push_back(role);
  d_.declared_at.push_back(s.location);
  return p;
}

void Checker::declare_predicates() {
  each<ast::PredicateDecl>([&](const ast::PredicateDecl& decl) {
    for (const ast::Signature& s : decl.signatures) {
      switch (decl.kind) {
        case ast::PredicateKind::fluent:
          add_predicate(s, model::PredicateKind::state, StateRole::fluent);
          break;
        case ast::PredicateKind::derived:
          add_predicate(s, model::PredicateKind::state, StateRole::derived);
          break;
        case ast::PredicateKind::action:
          add_predicate(s, model::PredicateKind::action, StateRole::fluent);
          break;
        case ast::PredicateKind::static_:
          claim_name(s.name, "static predicate");
          d_.statics.push_back({s.name.name, types_of(s), s.location});
          break;
      }
    }
  });
  // Action definitions declare their predicate when no declaration did.
  each<ast::Action>([&](const ast::Action& a) {
    if (d_.vocabulary->find_predicate(a.name.name)) return;
    ast::Signature s{a.location, a.name, {}};
    for (const ast::ActionParam& p : a.parameters) s.argument_types.push_back(p.type);
    add_predicate(s, model::PredicateKind::action, StateRole::fluent);
  });
  const auto& v = *d_.vocabulary;
  d_.observed.assign(v.num_predicates(), false);
  bool any_observe = false;
  each<ast::Observe>([&](const ast::Observe& o) {
    any_observe = true;
    for (const ast::Identifier& id : o.predicates) {
      auto p = v.find_predicate(id.name);
      if (!p || v.predicate(*p).kind != model::PredicateKind::state)
        fail(id.location, "'" + id.name +
                              "' is not a state predicate (only fluents and derived predicates "
                              "can be observed)");
      d_.observed[*p] = true;
    }
  });
  if (!any_observe)
    for (PredicateId p = 0; p < v.num_predicates(); ++p)
      d_.observed[p] = v.predicate(p).kind == model::PredicateKind::state;
}

PredicateId Checker::fluent_of(const ast::Identifier& id, std::size_t arity,
                               const char* use) const {
  const auto& v = *d_.vocabulary;
  auto p = v.find_predicate(id.name);
  if (!p) {
    const bool is_static = std::any_of(d_.statics.begin(), d_.statics.end(),
                                       [&](const StaticPredicate& s) { return s.name == id.name; });
    fail(id.location, is_static
                          ? "'" + id.name + "' is a static predicate; " + use + " only fluents"
                          : "unknown predicate '" + id.name + "'");
  }
  if (v.predicate(*p).kind != model::PredicateKind::state || d_.role[*p] != StateRole::fluent)
    fail(id.location,
         "'" + id.name + "' is " +
             (v.predicate(*p).kind == model::PredicateKind::action ? "an action predicate"
                                                                   : "a derived predicate") +
             "; " + use + " only fluents");
  check_arity(id, v.predicate(*p).arity(), arity);
  return *p;
}

void Checker::check_arity(const ast::Identifier& id, std::size_t expected, std::size_t given) {
  if (expected != given)
    fail(id.location, "wrong arity: '" + id.name + "' takes " + std::to_string(expected) +
                          " argument" + (expected == 1 ? "" : "s") + ", given " +
                          std::to_string(given));
}

void Checker::check_constant_type(const ast::Identifier& c, ConstantId id, TypeId expected,
                                  const std::string& pred, std::size_t position) const {
  const auto& v = *d_.vocabulary;
  if (!v.is_subtype(v.constant(id).type, expected))
    fail(c.location, "type mismatch: argument " + std::to_string(position + 1) + " of '" + pred +
                         "' must be of type '" + v.type(expected).name + "', but '" + c.name +
                         "' is of type '" + v.type(v.constant(id).type).name + "'");
}

AtomTemplate Checker::make_template(const ast::Atom& atom,
                                    const std::map<std::string, TypeId>& params, const char* use,
                                    bool allow_variables) const {
  const PredicateId p = fluent_of(atom.predicate, atom.arguments.size(), use);
  const auto& v = *d_.vocabulary;
  const model::Predicate& pred = v.predicate(p);
  AtomTemplate t{p, {}, atom.location};
  for (std::size_t i = 0; i < atom.arguments.size(); ++i) {
    const ast::Term& term = atom.arguments[i];
    if (term.is_variable()) {
      if (!allow_variables)
        fail(term.location,
             "a listed initial state must be ground, but '" + term.text + "' is a variable");
      auto it = params.find(term.text);
      if (it != params.end() && !v.is_subtype(it->second, pred.argument_types[i]) &&
          !v.is_subtype(pred.argument_types[i], it->second))
        fail(term.location, "type mismatch: argument " + std::to_string(i + 1) + " of '" +
                                pred.name + "' must be of type '" +
                                v.type(pred.argument_types[i]).name + "', but parameter " +
                                term.text + " is of type '" + v.type(it->second).name + "'");
      t.arguments.push_back({true, term.text, 0});
    } else {
      const ast::Identifier id{term.text, term.location};
      const ConstantId c = constant_of(id);
      check_constant_type(id, c, pred.argument_types[i], pred.name, i);
      t.arguments.push_back({false, {}, c});
    }
  }
  return t;
}

void Checker::define_facts() {
  const auto& v = *d_.vocabulary;
  each<ast::Facts>([&](const ast::Facts& f) {
    for (const ast::GroundAtom& atom : f.atoms) {
      auto it = std::find_if(d_.statics.begin(), d_.statics.end(), [&](const StaticPredicate& s) {
        return s.name == atom.predicate.name;
      });
      if (it == d_.statics.end())
        fail(atom.predicate.location, v.find_predicate(atom.predicate.name)
                                          ? "facts may only use static predicates, but '" +
                                                atom.predicate.name + "' is not static"
                                          : "unknown predicate '" + atom.predicate.name + "'");
      check_arity(atom.predicate, it->argument_types.size(), atom.arguments.size());
      StaticFact fact{static_cast<std::size_t>(it - d_.statics.begin()), {}, atom.location};
      for (std::size_t i = 0; i < atom.arguments.size(); ++i) {
        const ConstantId c = constant_of(atom.arguments[i]);
        check_constant_type(atom.arguments[i], c, it->argument_types[i], it->name, i);
        fact.arguments.push_back(c);
      }
      d_.facts.push_back(std::move(fact));
    }
  });
}

void Checker::define_knowledge_base() {
  each<ast::KnowledgeBase>(
      [&](const ast::KnowledgeBase& kb) { d_.knowledge_base.push_back(kb.code); });
  each<ast::Constraint>([&](const ast::Constraint& c) {
    for (const Constraint& other : d_.constraints)
      if (other.name == c.name.name)
        fail(c.name.location, "duplicate constraint '" + c.name.name + "' (the first is at " +
                                  where(other.location) + ")");
    d_.constraints.push_back({c.name.name, c.goal, c.location});
  });
}

void Checker::define_actions() {
  const auto& v = *d_.vocabulary;
  std::set<PredicateId> defined;
  each<ast::Action>([&](const ast::Action& a) {
    const PredicateId p = *v.find_predicate(a.name.name);
    if (v.predicate(p).kind != model::PredicateKind::action)
      fail(a.name.location, "'" + a.name.name + "' is a state predicate, not an action predicate");
    if (!defined.insert(p).second)
      fail(a.name.location, "a second definition of action '" + a.name.name + "'");
    d_.actions.push_back(define_action(a, p));
  });
  for (PredicateId p = 0; p < v.num_predicates(); ++p)
    if (v.predicate(p).kind == model::PredicateKind::action && !defined.contains(p))
      fail(d_.declared_at[p],
           "action '" + v.predicate(p).name + "' is declared but has no definition");
}

ActionSchema Checker::define_action(const ast::Action& a, PredicateId p) const {
  const auto& v = *d_.vocabulary;
  const model::Predicate& pred = v.predicate(p);
  check_arity(a.name, pred.arity(), a.parameters.size());
  ActionSchema schema{p,
                      {},
                      a.guarded_precondition ? a.guarded_precondition : a.precondition,
                      {},
                      a.outcome_generator,
                      a.location,
                      a.guarded_precondition.has_value()};
  std::map<std::string, TypeId> params;
  for (std::size_t i = 0; i < a.parameters.size(); ++i) {
    const ast::ActionParam& ap = a.parameters[i];
    const TypeId t = type_of(ap.type);
    if (t != pred.argument_types[i])
      fail(ap.type.location, "type mismatch: parameter " + ap.variable.name + " of '" + pred.name +
                                 "' is declared of type '" + v.type(pred.argument_types[i]).name +
                                 "'");
    if (!params.emplace(ap.variable.name, t).second)
      fail(ap.variable.location,
           "duplicate parameter " + ap.variable.name + " of action '" + pred.name + "'");
    schema.parameters.push_back(ap.variable.name);
  }
  double total = 0.0;
  for (const ast::Outcome& o : a.outcomes) {
    if (!(o.probability.value >= 0.0 && o.probability.value <= 1.0))
      fail(o.probability.location,
           "outcome probability " + o.probability.spelling + " is not in [0, 1]");
    total += o.probability.value;
    OutcomeSchema out{o.probability.value, {}, {}, o.location, {}};
    for (const ast::Atom& atom : o.add)
      out.add.push_back(make_template(atom, params, "effects may add"));
    for (const ast::Atom& atom : o.del)
      out.del.push_back(make_template(atom, params, "effects may delete"));
    std::vector<std::string> names = schema.parameters;
    out.effects = define_effects(o.effects, params, names, names.size(), pred.name, 0);
    schema.outcomes.push_back(std::move(out));
  }
  check_forall_names(schema, pred.name);
  if (!a.outcomes.empty() && std::abs(total - 1.0) > 1e-9)
    fail(a.location, "outcome probabilities of action '" + pred.name + "' sum to " + number(total) +
                         ", expected 1");
  return schema;
}

void Checker::define_rewards() {
  each<ast::Reward>([&](const ast::Reward& r) {
    if (r.action)
      d_.action_rewards.push_back(define_action_reward(r));
    else
      d_.state_rewards.push_back({r.value.value, *r.condition, r.location});
  });
}

// `reward v on a(t1, ..., tn) [when {| G |}];`: the pattern has the action's arity, its constants
// the types of the action's arguments, and a variable written twice arguments of related types.
ActionReward Checker::define_action_reward(const ast::Reward& r) const {
  const auto& v = *d_.vocabulary;
  const ast::Identifier& name = r.action->predicate;
  auto p = v.find_predicate(name.name);
  if (!p || v.predicate(*p).kind != model::PredicateKind::action)
    fail(name.location, "'" + name.name + "' is not an action predicate");
  const model::Predicate& pred = v.predicate(*p);
  ActionReward reward{r.value.value, *p, {}, r.condition, r.location};
  const std::vector<ast::Term>& pattern = r.action->arguments;
  if (!pattern.empty()) check_arity(name, pred.arity(), pattern.size());
  std::map<std::string, std::size_t> first_use;  // variable -> argument position
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const ast::Term& term = pattern[i];
    const TypeId type = pred.argument_types[i];
    if (!term.is_variable()) {
      const ast::Identifier id{term.text, term.location};
      const ConstantId c = constant_of(id);
      check_constant_type(id, c, type, pred.name, i);
      reward.arguments.push_back({false, {}, c});
      continue;
    }
    if (term.text != "_") {
      auto [it, fresh] = first_use.emplace(term.text, i);
      const TypeId before = pred.argument_types[it->second];
      if (!fresh && !v.is_subtype(before, type) && !v.is_subtype(type, before))
        fail(term.location, "type mismatch: variable " + term.text + " is argument " +
                                std::to_string(it->second + 1) + " of '" + pred.name +
                                "', of type '" + v.type(before).name + "', and argument " +
                                std::to_string(i + 1) + ", of type '" + v.type(type).name + "'");
    }
    reward.arguments.push_back({true, term.text, 0});
  }
  return reward;
}

void Checker::define_terminals() {
  each<ast::Terminal>([&](const ast::Terminal& t) { d_.terminals.push_back(t.condition); });
}

void Checker::define_goal_and_initial() {
  std::optional<SourceLocation> goal_at;
  each<ast::Goal>([&](const ast::Goal& g) {
    if (goal_at) fail(g.location, "a second goal (the first is at " + where(*goal_at) + ")");
    goal_at = g.location;
    d_.goal = g.condition;
  });
  if (!goal_at) fail(d_.location, "the domain has no goal: add `goal {| ... |};`");

  std::optional<SourceLocation> initial_at;
  each<ast::Initial>([&](const ast::Initial& init) {
    if (initial_at)
      fail(init.location,
           "a second initial distribution (the first is at " + where(*initial_at) + ")");
    initial_at = init.location;
    d_.initial.uniform = init.uniform;
    d_.initial.location = init.location;
    d_.initial.where = init.where;
    for (const ast::Atom& atom : init.templates)
      d_.initial.templates.push_back(make_template(atom, {}, "initial states hold"));
    double total = 0.0;
    for (const ast::WeightedState& s : init.states) {
      if (!(s.probability.value >= 0.0 && s.probability.value <= 1.0))
        fail(s.probability.location,
             "initial probability " + s.probability.spelling + " is not in [0, 1]");
      total += s.probability.value;
      std::vector<AtomTemplate> atoms;
      for (const ast::Atom& atom : s.atoms)
        atoms.push_back(make_template(atom, {}, "initial states hold", false));
      d_.initial.states.emplace_back(s.probability.value, std::move(atoms));
    }
    if (!init.uniform && std::abs(total - 1.0) > 1e-9)
      fail(init.location, "initial probabilities sum to " + number(total) + ", expected 1");
  });
  if (!initial_at) fail(d_.location, "the domain has no initial distribution: add `initial ...;`");
}

void Checker::define_discount_and_horizon() {
  std::optional<SourceLocation> discount_at, horizon_at;
  each<ast::Discount>([&](const ast::Discount& x) {
    if (discount_at)
      fail(x.location, "a second discount (the first is at " + where(*discount_at) + ")");
    discount_at = x.location;
    if (!(x.value.value >= 0.0 && x.value.value < 1.0))
      fail(x.value.location, "discount " + x.value.spelling + " is not in [0, 1)");
    d_.discount = x.value.value;
  });
  each<ast::Horizon>([&](const ast::Horizon& x) {
    if (horizon_at)
      fail(x.location, "a second horizon (the first is at " + where(*horizon_at) + ")");
    horizon_at = x.location;
    if (x.value < 1) fail(x.location, "horizon " + x.spelling + " must be at least 1");
    d_.horizon = static_cast<std::size_t>(x.value);
  });
}

void Checker::scan_prolog_texts() const {
  std::vector<const SourceText*> texts;
  for (const SourceText& t : d_.knowledge_base) texts.push_back(&t);
  for (const Constraint& c : d_.constraints) texts.push_back(&c.goal);
  for (const ActionSchema& a : d_.actions) {
    if (a.precondition) texts.push_back(&*a.precondition);
    if (a.outcome_generator) texts.push_back(&*a.outcome_generator);
    for (const OutcomeSchema& o : a.outcomes) add_conditions(o.effects, texts);
  }
  for (const StateReward& r : d_.state_rewards) texts.push_back(&r.condition);
  for (const ActionReward& r : d_.action_rewards)
    if (r.condition) texts.push_back(&*r.condition);
  for (const SourceText& t : d_.terminals) texts.push_back(&t);
  if (d_.goal) texts.push_back(&*d_.goal);
  if (d_.initial.where) texts.push_back(&*d_.initial.where);
  for (const SourceText* t : texts)
    if (auto problem = scan_prolog_text(*t)) fail(problem->location, problem->message);
}

}  // namespace rmdp::domain
