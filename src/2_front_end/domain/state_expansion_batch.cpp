// The part of a state's expansion that works on a batch: the initial states, the fluents of a
// batch handed to the state query in one call, the listed outcomes compiled to slots once, and the
// commit of an expansion to the state space.

#include <algorithm>
#include <exception>
#include <limits>
#include <set>

#include "state_expansion.hpp"

namespace rmdp::domain {
namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

}  // namespace

void Expansion::clear() {
  description.clear();
  reward = 0.0;
  goal = false;
  terminal = false;
  successors.clear();
  next_atoms.clear();
  error = nullptr;
}

void commit(StateSpace& space, std::size_t s, Expansion& e) {
  if (e.terminal) space.set_terminal(s);
  space.set_state(s, e.description, e.reward, e.goal);
  // The index's slots of all successors are asked for first, to be in cache when looked up.
  for (const Expansion::Successor& t : e.successors) space.prefetch(t.hash);
  const AtomId* next = e.next_atoms.data();
  for (const Expansion::Successor& t : e.successors) {
    space.add_transition(
        s, {t.action, space.intern({next, t.atoms}, t.hash), t.probability, t.reward});
    next += t.atoms;
  }
  if (e.error) std::rethrow_exception(e.error);
}

// The add and del lines of each action without nested effects, their variables as slots.
void StateExpander::compile_listed_outcomes() {
  listed_outcomes_.resize(d_.actions.size());
  for (std::size_t k = 0; k < d_.actions.size(); ++k) {
    const ActionSchema& a = d_.actions[k];
    if (a.outcome_generator || effects_.has_effects(k)) continue;
    std::vector<std::string> names = a.parameters;
    const auto variables = c_.program.effect_variables.find(k);
    if (variables != c_.program.effect_variables.end())
      names.insert(names.end(), variables->second.begin(), variables->second.end());
    const auto compile = [&](const AtomTemplate& t) {
      SlotAtom atom{&t, {}, {}, npos, {}};
      for (const TemplateTerm& term : t.arguments) {
        if (!term.is_variable) {
          atom.slots.push_back(npos);
          continue;
        }
        const auto it = std::find(names.begin(), names.end(), term.variable);
        if (it == names.end()) {
          if (atom.unbound.empty()) atom.unbound = term.variable;
          atom.slots.push_back(npos);
        } else {
          atom.slots.push_back(static_cast<std::size_t>(it - names.begin()));
        }
      }
      return atom;
    };
    for (const OutcomeSchema& o : a.outcomes) {
      ListedOutcome out{o.probability, {}, {}};
      for (const AtomTemplate& t : o.add) out.add.push_back(compile(t));
      for (const AtomTemplate& t : o.del) out.del.push_back(compile(t));
      listed_outcomes_[k].push_back(std::move(out));
    }
  }
}

// ---- initial states ----------------------------------------------------------------------------

void StateExpander::add_initial_states(StateSpace& space) {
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
  for (auto& [set, p] : initial) space.add_initial(space.intern(set), p);
}

// ---- a batch of states -------------------------------------------------------------------------

void StateExpander::expand(std::span<const Fluents> fluents, std::vector<Expansion>& out) {
  batch_ends_.clear();
  std::size_t n = 0;
  for (const Fluents f : fluents) {
    for (AtomId id : f) {
      auto it = ground_.find(id);
      if (it == ground_.end()) {
        const model::Atom atom = c_.states.atom(id);
        kb::GroundAtom g{c_.symbols.predicate_symbol[atom.predicate], {}};
        for (ConstantId c : atom.arguments) g.args.push_back(c_.symbols.constant_value[c]);
        it = ground_.emplace(id, std::move(g)).first;
      }
      if (n < batch_atoms_.size())
        batch_atoms_[n] = it->second;
      else
        batch_atoms_.push_back(it->second);
      ++n;
    }
    batch_ends_.push_back(n);
  }
  std::exception_ptr error;
  try {
    c_.query.evaluate(std::span<const kb::GroundAtom>(batch_atoms_.data(), n), batch_ends_,
                      batch_answers_, c_.limits);
  } catch (const kb::Error&) {
    error = std::current_exception();
  }
  const std::size_t answered = batch_answers_.size();
  out.resize(std::min(fluents.size(), answered + (error ? 1 : 0)));
  for (std::size_t i = 0; i < answered; ++i) {
    Expansion& e = out[i];
    e.clear();
    try {
      expand_one(fluents[i], batch_answers_[i], e);
    } catch (...) {
      e.error = std::current_exception();
      out.resize(i + 1);
      return;
    }
  }
  if (error) {
    Expansion& e = out[answered];
    e.clear();
    try {
      try {
        std::rethrow_exception(error);
      } catch (const kb::Error& k) {
        c_.messages.rethrow(k, "state " + describe(fluents[answered]));
      }
    } catch (...) {
      e.error = std::current_exception();
    }
  }
}

}  // namespace rmdp::domain
