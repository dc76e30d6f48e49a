#include "state_expansion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <tuple>

#include "rmdp/1_model/model/model_error.hpp"

namespace rmdp::domain {

namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

std::vector<std::vector<std::string>> effect_variables_of(const SearchContext& c) {
  std::vector<std::vector<std::string>> out(c.domain.actions.size());
  for (const auto& [k, variables] : c.program.effect_variables) out[k] = variables;
  return out;
}

}  // namespace

// Id of a computed state atom; `what()` says where it came from, for the error.
template <class What>
AtomId StateExpander::atom_id(PredicateId p, std::span<const ConstantId> args,
                              const SourceLocation& at, const What& what) const {
  atom_.predicate = p;
  atom_.arguments.assign(args.begin(), args.end());
  try {
    return c_.states.id(atom_);
  } catch (const model::VocabularyError& e) {
    throw DomainError(at, what() + " is ill-typed: " + e.what());
  }
}

StateExpander::StateExpander(const SearchContext& context, std::unique_ptr<kb::StateQuery> query)
    : own_query_(std::move(query)),
      c_{context.domain,  context.engine,  context.module, context.limits, context.messages,
         context.symbols, context.program, *own_query_,    context.states, context.actions},
      d_(context.domain),
      v_(*context.domain.vocabulary),
      effects_(context.domain, effect_variables_of(context), context.states, context.actions) {
  prepare();
}

StateExpander::StateExpander(const SearchContext& context)
    : c_(context),
      d_(context.domain),
      v_(*context.domain.vocabulary),
      effects_(context.domain, effect_variables_of(context), context.states, context.actions) {
  prepare();
}

void StateExpander::prepare() {
  when_base_.assign(d_.actions.size(), 0);
  const std::vector<WhenEffect> whens = when_effects(d_);
  for (std::size_t w = whens.size(); w-- > 0;) when_base_[whens[w].action] = w;
  last_listed_.assign(d_.actions.size(), npos);
  compile_listed_outcomes();
  make_roles();
  make_lookups();
}

// ---- one state ---------------------------------------------------------------------------------

void StateExpander::expand_one(Fluents fluents, const kb::StateAnswers& answers, Expansion& e) {
  answers_ = &answers;
  check_constraints(fluents);
  read_state(fluents, e);
  constraint_checks_ += d_.constraints.size();
  // Absorbing: the episode ends on entry.
  if (e.goal || e.terminal) return;
  add_listed_outcomes(fluents, e);
  for (const auto& [action, rows] : computed_outcomes(fluents))
    add_computed_outcomes(fluents, action, rows, e);
}

// A state that breaks B is reported before anything else about it.
void StateExpander::check_constraints(Fluents fluents) const {
  if (c_.symbols.violated.empty()) return;
  for (const kb::GroundAtom& g : answers_->atoms)
    if (const AnswerRole& r = role_of(g.predicate.handle()); r.violated != npos) {
      const Constraint& c = d_.constraints[r.violated];
      throw DomainError(c.location, "integrity constraint '" + c.name +
                                        "' is violated in the reachable state " +
                                        describe(fluents));
    }
}

// The state's description, reward, goal and terminal test, and the ground actions allowed in it
// with the bound variables of their (unique) solution.
void StateExpander::read_state(Fluents fluents, Expansion& e) {
  using Kind = AnswerRole::Kind;
  e.description.assign(fluents.begin(), fluents.end());
  effects_.clear_conditions();
  reward_conditions_.clear();
  listed_.clear();
  listed_args_.clear();
  std::fill(last_listed_.begin(), last_listed_.end(), npos);
  for (const kb::GroundAtom& g : answers_->atoms) {
    const AnswerRole& r = role_of(g.predicate.handle());
    switch (r.kind) {
      case Kind::when:
        record_condition(g, r.index, fluents);
        break;
      case Kind::goal:
        e.goal = true;
        break;
      case Kind::action_reward:
        reward_conditions_.emplace(r.index, constants_of(g, fluents));
        break;
      case Kind::terminal:
        e.terminal = true;
        break;
      case Kind::reward:
        e.reward += d_.state_rewards[r.index].value;
        break;
      case Kind::listed:
        add_listed(r.index, constants_of(g, fluents), fluents);
        break;
      case Kind::derived:
        e.description.push_back(atom_id(static_cast<PredicateId>(r.index), constants_of(g, fluents),
                                        d_.declared_at[r.index],
                                        [&] { return "derived atom " + c_.engine.to_string(g); }));
        break;
      case Kind::other:
        break;
    }
  }
  effects_.sort_conditions();
  sort_listed();
  std::sort(e.description.begin(), e.description.end());
}

// A ground action allowed in the state, with its effect variables (`args`: both). The answers of
// one action come sorted with its parameters first, so that those of one ground action are
// consecutive: a repeated ground action is one of the action's last entry.
void StateExpander::add_listed(std::size_t k, const std::vector<ConstantId>& args,
                               Fluents fluents) {
  const std::size_t m = d_.actions[k].parameters.size();
  if (const std::size_t last = last_listed_[k]; last != npos) {
    const ConstantId* previous = listed_args_.data() + listed_[last].offset;
    if (std::equal(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(m), previous)) {
      if (!std::equal(args.begin() + static_cast<std::ptrdiff_t>(m), args.end(), previous + m)) {
        const std::vector<ConstantId> params(args.begin(),
                                             args.begin() + static_cast<std::ptrdiff_t>(m));
        throw DomainError(d_.actions[k].location,
                          "the precondition of " + action_name(k, params) +
                              " binds its effect variables in two ways in state " +
                              describe(fluents) + ": the effects must be determined by the action");
      }
      return;
    }
  }
  last_listed_[k] = listed_.size();
  listed_.push_back({k, listed_args_.size()});
  listed_args_.insert(listed_args_.end(), args.begin(), args.end());
}

// By action, then parameters: the order of a map keyed by (action, parameters).
void StateExpander::sort_listed() {
  std::sort(listed_.begin(), listed_.end(), [&](const Listed& x, const Listed& y) {
    if (x.k != y.k) return x.k < y.k;
    const std::size_t m = d_.actions[x.k].parameters.size();
    const ConstantId* a = listed_args_.data() + x.offset;
    const ConstantId* b = listed_args_.data() + y.offset;
    return std::lexicographical_compare(a, a + m, b, b + m);
  });
}

// The arguments of an answer of a derived predicate or of an action's precondition.
const std::vector<ConstantId>& StateExpander::constants_of(const kb::GroundAtom& g,
                                                           Fluents fluents) {
  std::vector<ConstantId>& args = args_;
  args.clear();
  for (const kb::Constant& c : g.args) {
    auto id = constant_of(c);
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

void StateExpander::add_listed_outcomes(Fluents fluents, Expansion& e) {
  for (const Listed& l : listed_) {
    const ActionSchema& a = d_.actions[l.k];
    const std::size_t m = a.parameters.size();
    const ConstantId* args = listed_args_.data() + l.offset;
    if (effects_.has_effects(l.k)) {
      add_effect_outcomes(fluents, l.k, args, e);
      continue;
    }
    const AtomId action = m == 0 && action_ids_[l.k] != std::numeric_limits<AtomId>::max()
                              ? action_ids_[l.k]
                              : action_id(a.predicate, {args, m});
    for (const ListedOutcome& o : listed_outcomes_[l.k]) {
      add_.clear();
      del_.clear();
      for (const SlotAtom& t : o.add) add_.push_back(instantiate(t, args, action));
      for (const SlotAtom& t : o.del) del_.push_back(instantiate(t, args, action));
      const std::size_t begin = e.next_atoms.size();
      apply(fluents, add_, del_, e.next_atoms);
      add_transition(e, action, begin, o.probability);
    }
  }
}

// ---- computed outcomes -------------------------------------------------------------------------

// The answers of the actions with computed outcomes, grouped by ground action.
std::map<StateExpander::GroundAction, std::vector<const kb::Value*>>
StateExpander::computed_outcomes(Fluents fluents) const {
  std::map<GroundAction, std::vector<const kb::Value*>> out;
  for (const kb::Value& t : answers_->terms) {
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
void StateExpander::fail_on_term(const kb::Value& t, Fluents fluents) const {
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
    const std::size_t e = c_.program.effect_variables.at(k).size();
    const std::string& action = v_.predicate(d_.actions[k].predicate).name;
    for (std::size_t i = m; i < std::min(t.args().size(), m + e); ++i)
      if (t.args()[i].is_variable())
        throw DomainError(d_.actions[k].location,
                          "variable " + c_.program.effect_variables.at(k)[i - m] + " of " + action +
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

void StateExpander::add_computed_outcomes(Fluents fluents, const GroundAction& ground,
                                          const std::vector<const kb::Value*>& rows, Expansion& e) {
  const auto& [k, params] = ground;
  const ActionSchema& a = d_.actions[k];
  const std::size_t m = a.parameters.size();
  if (rows.size() > 1)
    throw DomainError(a.location,
                      "the precondition of " + action_name(k, params) +
                          " has several solutions that compute different outcomes in state " +
                          describe(fluents) + ": the outcomes must be determined by the action");
  const AtomId action = c_.actions.id({a.predicate, params});
  const kb::Value& outcomes = rows.front()->args()[m];
  if (outcomes.kind() != kb::Value::Kind::list || outcomes.args().empty())
    throw DomainError(a.outcome_generator->start,
                      "the outcomes of " + action_name(k, params) + " have no solution in state " +
                          describe(fluents) + " although its precondition holds");
  double total = 0.0;
  for (const kb::Value& o : outcomes.args()) {
    const double p = probability_of(o.args()[0], a, action);
    total += p;
    std::vector<AtomId> add = effect_atoms(o.args()[1], a, action);
    std::vector<AtomId> del = effect_atoms(o.args()[2], a, action);
    const std::size_t begin = e.next_atoms.size();
    apply(fluents, add, del, e.next_atoms);
    add_transition(e, action, begin, p);
  }
  if (std::abs(total - 1.0) > 1e-9)
    throw DomainError(a.outcome_generator->start,
                      "the outcome probabilities of " + action_name(k, params) + " sum to " +
                          std::to_string(total) + ", expected 1, in state " + describe(fluents));
}

double StateExpander::probability_of(const kb::Value& prob, const ActionSchema& a,
                                     AtomId action) const {
  double p = 0.0;
  if (prob.kind() == kb::Value::Kind::integer)
    p = static_cast<double>(prob.as_integer());
  else if (prob.kind() == kb::Value::Kind::floating)
    p = prob.as_floating();
  else
    throw DomainError(a.outcome_generator->start,
                      "the outcomes of " + c_.actions.to_string(action) + " bind Prob to " +
                          prob.to_string() + ", not a number");
  if (!(p >= 0.0 && p <= 1.0))
    throw DomainError(a.outcome_generator->start,
                      "the outcomes of " + c_.actions.to_string(action) + " have probability " +
                          prob.to_string() + ", not in [0, 1]");
  return p;
}

// The fluents kept are sorted already (a state's are): each added atom is put in its place.
void StateExpander::apply(Fluents fluents, std::vector<AtomId>& add, std::vector<AtomId>& del,
                          std::vector<AtomId>& out) {
  std::sort(del.begin(), del.end());
  const std::size_t begin = out.size();
  for (AtomId a : fluents)
    if (!std::binary_search(del.begin(), del.end(), a)) out.push_back(a);
  for (const AtomId a : add) {
    const auto at =
        std::lower_bound(out.begin() + static_cast<std::ptrdiff_t>(begin), out.end(), a);
    if (at == out.end() || *at != a) out.insert(at, a);
  }
}

// A successor with R(s, a, s'); an outcome of probability 0 is no transition.
void StateExpander::add_transition(Expansion& e, AtomId action, std::size_t begin,
                                   double probability, double effect_reward) const {
  if (probability == 0.0) {
    e.next_atoms.resize(begin);
    return;
  }
  const double reward = effect_reward + action_reward(action);
  const Fluents next(e.next_atoms.data() + begin, e.next_atoms.size() - begin);
  e.successors.push_back({action, static_cast<std::uint32_t>(next.size()), StateSpace::hash(next),
                          probability, reward});
}

// R(s, a, s') of the action rewards whose pattern matches the ground action and whose condition
// held in the state being expanded.
double StateExpander::action_reward(AtomId action) const {
  double reward = 0.0;
  if (d_.action_rewards.empty()) return reward;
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

std::string StateExpander::describe(Fluents fluents) const {
  return to_string(model::StateDescription(fluents), c_.states);
}

std::string StateExpander::action_name(std::size_t k, const std::vector<ConstantId>& args) const {
  return c_.actions.to_string(c_.actions.id({d_.actions[k].predicate, args}));
}

AtomId StateExpander::action_id(PredicateId predicate, std::span<const ConstantId> args) const {
  atom_.predicate = predicate;
  atom_.arguments.assign(args.begin(), args.end());
  return c_.actions.id(atom_);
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
  return atom_id(t.predicate, args, t.location, [&] { return "effect atom of " + action; });
}

// An effect atom of a listed outcome, its slots bound to the ground action's `args`.
AtomId StateExpander::instantiate(const SlotAtom& t, const ConstantId* args, AtomId action) const {
  if (!t.unbound.empty())
    throw DomainError(t.source->location, "variable " + t.unbound + " of " +
                                              c_.actions.to_string(action) +
                                              " is not bound by the precondition");
  constexpr AtomId none_id = std::numeric_limits<AtomId>::max();
  AtomId* known = nullptr;
  if (t.only_slot != npos) {
    const ConstantId c = args[t.only_slot];
    if (c < t.ids.size()) {
      known = &t.ids[c];
      if (*known != none_id) return *known;
    }
  }
  model::Atom& atom = atom_;
  atom.predicate = t.source->predicate;
  atom.arguments.clear();
  for (std::size_t i = 0; i < t.slots.size(); ++i)
    atom.arguments.push_back(t.slots[i] == npos ? t.source->arguments[i].constant
                                                : args[t.slots[i]]);
  try {
    const AtomId id = c_.states.id(atom);
    if (known != nullptr) *known = id;
    return id;
  } catch (const model::VocabularyError& e) {
    throw DomainError(t.source->location, "effect atom of " + c_.actions.to_string(action) +
                                              " is ill-typed: " + e.what());
  }
}

// The atoms of a computed effect list (a kb::Value list of atoms).
std::vector<AtomId> StateExpander::effect_atoms(const kb::Value& list, const ActionSchema& a,
                                                AtomId action_id) const {
  if (list.kind() != kb::Value::Kind::list)
    throw DomainError(a.outcome_generator->start,
                      "the outcomes of " + c_.actions.to_string(action_id) +
                          " must bind Add and Del to lists, got " + list.to_string());
  std::vector<AtomId> out;
  for (const kb::Value& atom : list.args()) {
    auto p = (atom.kind() == kb::Value::Kind::atom || atom.kind() == kb::Value::Kind::compound)
                 ? v_.find_predicate(atom.name())
                 : std::nullopt;
    if (!p || v_.predicate(*p).kind != model::PredicateKind::state ||
        d_.role[*p] != StateRole::fluent)
      throw DomainError(a.outcome_generator->start,
                        "the outcomes of " + c_.actions.to_string(action_id) + " name " +
                            atom.to_string() + ", which is not a fluent atom");
    std::vector<ConstantId> args;
    for (const kb::Value& x : atom.args()) {
      auto c = c_.symbols.constant_of(x);
      if (!c)
        throw DomainError(a.outcome_generator->start,
                          "the outcomes of " + c_.actions.to_string(action_id) + " hold " +
                              atom.to_string() + ": '" + x.to_string() + "' is not a constant");
      args.push_back(*c);
    }
    out.push_back(atom_id(*p, args, a.outcome_generator->start, [&] {
      return "outcome atom " + atom.to_string() + " of " + c_.actions.to_string(action_id);
    }));
  }
  return out;
}

}  // namespace rmdp::domain
