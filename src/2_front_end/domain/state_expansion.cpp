#include "state_expansion.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <tuple>

#include "rmdp/1_model/model/model_error.hpp"

namespace rmdp::domain {

namespace {

std::vector<std::vector<std::string>> effect_variables_of(const SearchContext& c) {
  std::vector<std::vector<std::string>> out(c.domain.actions.size());
  for (const auto& [k, variables] : c.program.effect_variables) out[k] = variables;
  return out;
}

}  // namespace

StateExpander::StateExpander(const SearchContext& context, StateSpace& space)
    : c_(context),
      d_(context.domain),
      v_(*context.domain.vocabulary),
      space_(space),
      effects_(context.domain, effect_variables_of(context), context.states) {
  when_base_.assign(d_.actions.size(), 0);
  const std::vector<WhenEffect> whens = when_effects(d_);
  for (std::size_t w = whens.size(); w-- > 0;) when_base_[whens[w].action] = w;
}

// ---- initial states ----------------------------------------------------------------------------

void StateExpander::add_initial_states() {
  std::vector<std::pair<FluentSet, double>> initial;
  auto sorted = [](FluentSet set) {
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
    return set;
  };
  if (d_.initial.uniform) {
    const std::vector<std::string>& variables = c_.program.initial_variables;
    const kb::Solutions rows = c_.engine.query_all(c_.module, c_.program.initial_goal(), c_.limits);
    std::set<FluentSet> distinct;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      std::map<std::string, ConstantId> binding;
      for (const std::string& var : variables) {
        const kb::Value& x = rows.at(r, var);
        auto c = c_.symbols.constant_of(x);
        if (!c)
          throw DomainError(d_.initial.location, "the initial condition binds " + var + " to " +
                                                     x.to_string() + ", which is not a constant");
        binding[var] = *c;
      }
      FluentSet set;
      for (const AtomTemplate& t : d_.initial.templates)
        set.push_back(instantiate(t, binding, "the initial distribution"));
      distinct.insert(sorted(std::move(set)));
    }
    for (const FluentSet& set : distinct)
      initial.emplace_back(set, 1.0 / static_cast<double>(distinct.size()));
  } else {
    for (const auto& [p, atoms] : d_.initial.states) {
      FluentSet set;
      for (const AtomTemplate& t : atoms)
        set.push_back(instantiate(t, {}, "the initial distribution"));
      initial.emplace_back(sorted(std::move(set)), p);
    }
  }
  if (initial.empty())
    throw DomainError(
        d_.initial.location,
        "the reachable state space is empty: no state satisfies the initial condition");
  for (auto& [set, p] : initial) space_.add_initial(space_.intern(set), p);
}

// ---- one state ---------------------------------------------------------------------------------

void StateExpander::expand(std::size_t s) {
  const FluentSet fluents = space_.fluents(s);  // a copy: interning successors may move it
  evaluate(fluents);
  check_constraints(fluents);
  const auto listed = read_state(s, fluents);
  constraint_checks_ += d_.constraints.size();
  // Absorbing: the episode ends on entry.
  if (space_.is_goal(s) || space_.is_terminal(s)) return;
  add_listed_outcomes(s, fluents, listed);
  for (const auto& [action, rows] : computed_outcomes(fluents))
    add_computed_outcomes(s, fluents, action, rows);
}

void StateExpander::evaluate(const FluentSet& fluents) {
  std::vector<kb::GroundAtom> state;
  for (AtomId id : fluents) {
    const model::Atom atom = c_.states.atom(id);
    kb::GroundAtom g{c_.symbols.predicate_symbol[atom.predicate], {}};
    for (ConstantId c : atom.arguments) g.args.push_back(c_.symbols.constant_value[c]);
    state.push_back(std::move(g));
  }
  try {
    c_.program.state_query.evaluate(state, atoms_, terms_, c_.limits);
  } catch (const kb::Error& e) {
    c_.messages.rethrow(e, "state " + describe(fluents));
  }
}

// A state that breaks B is reported before anything else about it.
void StateExpander::check_constraints(const FluentSet& fluents) const {
  for (const kb::GroundAtom& g : atoms_)
    if (auto v = c_.symbols.violated.find(g.predicate.handle()); v != c_.symbols.violated.end()) {
      const Constraint& c = d_.constraints[v->second];
      throw DomainError(c.location, "integrity constraint '" + c.name +
                                        "' is violated in the reachable state " +
                                        describe(fluents));
    }
}

// The state's description, reward and goal test; returns per listed ground action the bound
// variables of its (unique) solution.
std::map<StateExpander::GroundAction, std::vector<ConstantId>> StateExpander::read_state(
    std::size_t s, const FluentSet& fluents) {
  const KbSymbols& sym = c_.symbols;
  std::vector<AtomId> description(fluents.begin(), fluents.end());
  bool goal = false;
  double reward = 0.0;
  std::map<GroundAction, std::vector<ConstantId>> listed;
  effects_.clear_conditions();
  reward_conditions_.clear();
  for (const kb::GroundAtom& g : atoms_) {
    const std::uintptr_t h = g.predicate.handle();
    if (auto w = sym.when_condition.find(h); w != sym.when_condition.end()) {
      record_condition(g, w->second, fluents, listed);
    } else if (h == sym.goal) {
      goal = true;
    } else if (read_reward_or_terminal(s, g, fluents)) {
    } else if (auto r = sym.reward.find(h); r != sym.reward.end()) {
      reward += d_.state_rewards[r->second].value;
    } else if (auto a = sym.listed_action.find(h); a != sym.listed_action.end()) {
      add_listed(listed, a->second, constants_of(g, fluents), fluents);
    } else if (auto p = sym.symbol_predicate.find(h); p != sym.symbol_predicate.end()) {
      description.push_back(atom_id(p->second, constants_of(g, fluents), d_.declared_at[p->second],
                                    "derived atom " + c_.engine.to_string(g)));
    }
  }
  effects_.sort_conditions();
  std::sort(description.begin(), description.end());
  space_.set_state(s, std::move(description), reward, goal);
  return listed;
}

// An answer of an action reward's condition (the arguments it holds for) or of a terminal
// condition; false for any other answer.
bool StateExpander::read_reward_or_terminal(std::size_t s, const kb::GroundAtom& g,
                                            const FluentSet& fluents) {
  const std::uintptr_t h = g.predicate.handle();
  if (auto r = c_.symbols.action_reward.find(h); r != c_.symbols.action_reward.end()) {
    reward_conditions_.emplace(r->second, constants_of(g, fluents));
    return true;
  }
  if (c_.symbols.terminal.contains(h)) {
    space_.set_terminal(s);
    return true;
  }
  return false;
}

// A ground action allowed in the state, with its effect variables (`args`: both).
void StateExpander::add_listed(std::map<GroundAction, std::vector<ConstantId>>& listed,
                               std::size_t k, const std::vector<ConstantId>& args,
                               const FluentSet& fluents) const {
  const std::size_t m = d_.actions[k].parameters.size();
  std::vector<ConstantId> params(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(m));
  std::vector<ConstantId> bound(args.begin() + static_cast<std::ptrdiff_t>(m), args.end());
  auto [it, fresh] = listed.emplace(std::make_pair(k, params), bound);
  if (!fresh && it->second != bound)
    throw DomainError(d_.actions[k].location,
                      "the precondition of " + action_name(k, params) +
                          " binds its effect variables in two ways in state " + describe(fluents) +
                          ": the effects must be determined by the action");
}

// The arguments of an answer of a derived predicate or of an action's precondition.
std::vector<ConstantId> StateExpander::constants_of(const kb::GroundAtom& g,
                                                    const FluentSet& fluents) const {
  std::vector<ConstantId> args;
  for (const kb::Constant& c : g.args) {
    auto id = c_.symbols.constant_of(c);
    if (!id) {
      // The user's construct that produced g.
      const std::uintptr_t h = g.predicate.handle();
      std::string what;
      SourceLocation at;
      if (auto a = c_.symbols.listed_action.find(h); a != c_.symbols.listed_action.end()) {
        what = "the precondition of action '" + v_.predicate(d_.actions[a->second].predicate).name +
               "'";
        at = d_.actions[a->second].location;
      } else {
        const PredicateId p = c_.symbols.symbol_predicate.at(h);
        what = "derived predicate '" + v_.predicate(p).name + "'";
        at = d_.declared_at[p];
      }
      const std::string value =
          c.is_integer() ? std::to_string(c.as_integer()) : c_.engine.name(c.symbol());
      throw DomainError(at, what + " gives '" + value +
                                "', which is not a constant of the domain (in state " +
                                describe(fluents) + ")");
    }
    args.push_back(*id);
  }
  return args;
}

// ---- listed outcomes ---------------------------------------------------------------------------

void StateExpander::add_listed_outcomes(
    std::size_t s, const FluentSet& fluents,
    const std::map<GroundAction, std::vector<ConstantId>>& listed) {
  for (const auto& [key, bound] : listed) {
    const auto& [k, params] = key;
    const ActionSchema& a = d_.actions[k];
    if (effects_.has_effects(k)) {
      add_effect_outcomes(s, fluents, k, params, bound);
      continue;
    }
    const std::vector<std::string>& variables = c_.program.effect_variables[k];
    std::map<std::string, ConstantId> binding;
    for (std::size_t i = 0; i < params.size(); ++i) binding[a.parameters[i]] = params[i];
    for (std::size_t i = 0; i < bound.size(); ++i) binding[variables[i]] = bound[i];
    const std::string name = action_name(k, params);
    const AtomId action = c_.actions.id({a.predicate, params});
    for (const OutcomeSchema& o : a.outcomes) {
      std::vector<AtomId> add, del;
      for (const AtomTemplate& t : o.add) add.push_back(instantiate(t, binding, name));
      for (const AtomTemplate& t : o.del) del.push_back(instantiate(t, binding, name));
      add_transition(s, action, apply(fluents, add, del), o.probability);
    }
  }
}

// ---- computed outcomes -------------------------------------------------------------------------

// The answers of the actions with computed outcomes, grouped by ground action.
std::map<StateExpander::GroundAction, std::vector<const kb::Value*>>
StateExpander::computed_outcomes(const FluentSet& fluents) const {
  std::map<GroundAction, std::vector<const kb::Value*>> out;
  for (const kb::Value& t : terms_) {
    const kb::Symbol functor = c_.engine.symbol(t.name());
    auto it = c_.symbols.computed_action.find(functor.handle());
    if (it == c_.symbols.computed_action.end()) fail_on_term(t, fluents);
    const std::size_t k = it->second, m = d_.actions[k].parameters.size();
    std::vector<ConstantId> params;
    for (std::size_t i = 0; i < m; ++i) {
      auto c = c_.symbols.constant_of(t.args()[i]);
      if (!c)
        throw DomainError(d_.actions[k].location,
                          "the precondition of action '" +
                              v_.predicate(d_.actions[k].predicate).name + "' binds parameter " +
                              d_.actions[k].parameters[i] + " to " + t.args()[i].to_string() +
                              ", which is not a constant of the domain");
      params.push_back(*c);
    }
    out[{k, params}].push_back(&t);
  }
  return out;
}

// An answer with a non-constant argument that is not a computed action's: a listed action's or a
// derived predicate's.
void StateExpander::fail_on_term(const kb::Value& t, const FluentSet& fluents) const {
  const kb::Symbol functor = c_.engine.symbol(t.name());
  std::optional<std::size_t> listed_k;
  if (auto listed = c_.symbols.listed_action.find(functor.handle());
      listed != c_.symbols.listed_action.end())
    listed_k = listed->second;
  else if (auto when = c_.symbols.when_condition.find(functor.handle());
           when != c_.symbols.when_condition.end())
    listed_k = when->second;  // it holds its action's answer
  if (listed_k) {
    // An effect variable left unbound by the precondition.
    const std::size_t k = *listed_k, m = d_.actions[k].parameters.size();
    const std::size_t e = c_.program.effect_variables[k].size();
    const std::string& action = v_.predicate(d_.actions[k].predicate).name;
    for (std::size_t i = m; i < std::min(t.args().size(), m + e); ++i)
      if (t.args()[i].is_variable())
        throw DomainError(d_.actions[k].location,
                          "variable " + c_.program.effect_variables[k][i - m] + " of " + action +
                              " is not bound by the precondition (in state " + describe(fluents) +
                              ")");
    throw DomainError(d_.actions[k].location, "the precondition of " + action +
                                                  " binds a parameter or effect variable to " +
                                                  t.to_string() + ", not to constants");
  }
  const auto p = v_.find_predicate(t.name());
  if (!p) throw Error("domain '" + d_.name + "': a derived result is not a flat ground atom");
  throw DomainError(d_.declared_at[*p],
                    "derived predicate '" + t.name() + "' gives " + t.to_string() +
                        ", whose arguments are not all constants of the domain (in state " +
                        describe(fluents) + ")");
}

void StateExpander::add_computed_outcomes(std::size_t s, const FluentSet& fluents,
                                          const GroundAction& ground,
                                          const std::vector<const kb::Value*>& rows) {
  const auto& [k, params] = ground;
  const ActionSchema& a = d_.actions[k];
  const std::size_t m = a.parameters.size();
  const std::string name = action_name(k, params);
  if (rows.size() > 1)
    throw DomainError(a.location,
                      "the precondition of " + name +
                          " has several solutions that compute different outcomes in state " +
                          describe(fluents) + ": the outcomes must be determined by the action");
  const AtomId action = c_.actions.id({a.predicate, params});
  const kb::Value& outcomes = rows.front()->args()[m];
  if (outcomes.kind() != kb::Value::Kind::list || outcomes.args().empty())
    throw DomainError(a.outcome_generator->start,
                      "the outcomes of " + name + " have no solution in state " +
                          describe(fluents) + " although its precondition holds");
  double total = 0.0;
  for (const kb::Value& o : outcomes.args()) {
    const double p = probability_of(o.args()[0], a, name);
    total += p;
    add_transition(
        s, action,
        apply(fluents, effect_atoms(o.args()[1], a, name), effect_atoms(o.args()[2], a, name)), p);
  }
  if (std::abs(total - 1.0) > 1e-9)
    throw DomainError(a.outcome_generator->start,
                      "the outcome probabilities of " + name + " sum to " + std::to_string(total) +
                          ", expected 1, in state " + describe(fluents));
}

double StateExpander::probability_of(const kb::Value& prob, const ActionSchema& a,
                                     const std::string& name) const {
  double p = 0.0;
  if (prob.kind() == kb::Value::Kind::integer)
    p = static_cast<double>(prob.as_integer());
  else if (prob.kind() == kb::Value::Kind::floating)
    p = prob.as_floating();
  else
    throw DomainError(a.outcome_generator->start, "the outcomes of " + name + " bind Prob to " +
                                                      prob.to_string() + ", not a number");
  if (!(p >= 0.0 && p <= 1.0))
    throw DomainError(a.outcome_generator->start, "the outcomes of " + name + " have probability " +
                                                      prob.to_string() + ", not in [0, 1]");
  return p;
}

// The fluents after an outcome: `del` removed, `add` added.
FluentSet StateExpander::apply(const FluentSet& fluents, std::vector<AtomId> add,
                               std::vector<AtomId> del) {
  std::sort(del.begin(), del.end());
  FluentSet next;
  for (AtomId a : fluents)
    if (!std::binary_search(del.begin(), del.end(), a)) next.push_back(a);
  next.insert(next.end(), add.begin(), add.end());
  std::sort(next.begin(), next.end());
  next.erase(std::unique(next.begin(), next.end()), next.end());
  return next;
}

// A successor with R(s, a, s'); an outcome of probability 0 is no transition.
void StateExpander::add_transition(std::size_t s, AtomId action, FluentSet next, double probability,
                                   double effect_reward) {
  if (probability == 0.0) return;
  const double reward = effect_reward + action_reward(action);
  const std::size_t n = space_.intern(std::move(next));
  space_.add_transition(s, {action, n, probability, reward});
}

// R(s, a, s') of the action rewards whose pattern matches the ground action and whose condition
// held in the state being expanded.
double StateExpander::action_reward(AtomId action) const {
  double reward = 0.0;
  const PredicateId p = c_.actions.predicate_of(action);
  std::optional<model::Atom> atom;  // only for a pattern or a condition
  for (std::size_t i = 0; i < d_.action_rewards.size(); ++i) {
    const ActionReward& r = d_.action_rewards[i];
    if (r.action != p) continue;
    if (!r.arguments.empty() || r.condition) {
      if (!atom) atom = c_.actions.atom(action);
      if (!matches(r.arguments, atom->arguments)) continue;
      if (r.condition &&
          !reward_conditions_.contains(
              {i, r.arguments.empty() ? std::vector<ConstantId>{} : atom->arguments}))
        continue;
    }
    reward += r.value;
  }
  return reward;
}

// Whether the ground arguments match a pattern (empty: any); `_` matches anything, another
// variable the same constant wherever it occurs.
bool StateExpander::matches(const std::vector<TemplateTerm>& pattern,
                            const std::vector<ConstantId>& args) {
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const TemplateTerm& t = pattern[i];
    if (!t.is_variable) {
      if (t.constant != args[i]) return false;
      continue;
    }
    if (t.variable == "_") continue;
    for (std::size_t j = 0; j < i; ++j)
      if (pattern[j].is_variable && pattern[j].variable == t.variable && args[j] != args[i])
        return false;
  }
  return true;
}

// ---- atoms -------------------------------------------------------------------------------------

std::string StateExpander::describe(const FluentSet& fluents) const {
  return to_string(model::StateDescription(fluents), c_.states);
}

std::string StateExpander::action_name(std::size_t k, const std::vector<ConstantId>& args) const {
  return c_.actions.to_string(c_.actions.id({d_.actions[k].predicate, args}));
}

// Id of a computed state atom; `what` says where it came from for the error.
AtomId StateExpander::atom_id(PredicateId p, const std::vector<ConstantId>& args,
                              const SourceLocation& at, const std::string& what) const {
  try {
    return c_.states.id({p, args});
  } catch (const model::VocabularyError& e) {
    throw DomainError(at, what + " is ill-typed: " + e.what());
  }
}

AtomId StateExpander::instantiate(const AtomTemplate& t,
                                  const std::map<std::string, ConstantId>& binding,
                                  const std::string& action) const {
  std::vector<ConstantId> args;
  for (const TemplateTerm& a : t.arguments) {
    if (!a.is_variable) {
      args.push_back(a.constant);
      continue;
    }
    auto it = binding.find(a.variable);
    if (it == binding.end())
      throw DomainError(t.location, "variable " + a.variable + " of " + action +
                                        " is not bound by the precondition");
    args.push_back(it->second);
  }
  return atom_id(t.predicate, args, t.location, "effect atom of " + action);
}

// The atoms of a computed effect list (a kb::Value list of atoms).
std::vector<AtomId> StateExpander::effect_atoms(const kb::Value& list, const ActionSchema& a,
                                                const std::string& action) const {
  if (list.kind() != kb::Value::Kind::list)
    throw DomainError(
        a.outcome_generator->start,
        "the outcomes of " + action + " must bind Add and Del to lists, got " + list.to_string());
  std::vector<AtomId> out;
  for (const kb::Value& atom : list.args()) {
    auto p = (atom.kind() == kb::Value::Kind::atom || atom.kind() == kb::Value::Kind::compound)
                 ? v_.find_predicate(atom.name())
                 : std::nullopt;
    if (!p || v_.predicate(*p).kind != model::PredicateKind::state ||
        d_.role[*p] != StateRole::fluent)
      throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " name " +
                                                        atom.to_string() +
                                                        ", which is not a fluent atom");
    std::vector<ConstantId> args;
    for (const kb::Value& x : atom.args()) {
      auto c = c_.symbols.constant_of(x);
      if (!c)
        throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " hold " +
                                                          atom.to_string() + ": '" + x.to_string() +
                                                          "' is not a constant");
      args.push_back(*c);
    }
    out.push_back(atom_id(*p, args, a.outcome_generator->start,
                          "outcome atom " + atom.to_string() + " of " + action));
  }
  return out;
}

}  // namespace rmdp::domain
