// The part of a state's expansion for listed outcomes with nested effects: the answers of the
// when conditions read into the evaluator, and the outcomes of the effect trees merged into
// transitions.

#include <algorithm>
#include <cstdint>
#include <tuple>

#include "state_expansion.hpp"

namespace rmdp::domain {

// ---- nested effects ----------------------------------------------------------------------------

// An answer of action k's when conditions: the ground action, the condition's number J among the
// action's (-1: the ground action is allowed, whatever its conditions), and the forall binding
// for which condition J holds.
void StateExpander::record_condition(const kb::GroundAtom& g, std::size_t k, Fluents fluents) {
  const std::size_t bound =
      d_.actions[k].parameters.size() + c_.program.effect_variables.at(k).size();
  const std::int64_t number = g.args[bound].as_integer();
  const std::size_t w = when_base_[k] + static_cast<std::size_t>(std::max<std::int64_t>(0, number));
  const std::size_t depth = number < 0 ? 0 : effects_.forall_depth(w);
  std::vector<ConstantId>& row = number < 0 ? effect_binding_ : effects_.record_condition(w);
  row.clear();
  for (std::size_t i = 0; i < bound + 1 + depth; ++i) {
    if (i == bound) continue;
    const kb::Constant& c = g.args[i];
    auto id = constant_of(c);
    if (!id) {
      const std::string value =
          c.is_integer() ? std::to_string(c.as_integer()) : c_.engine.name(c.symbol());
      throw DomainError(
          d_.actions[k].location,
          "the precondition of action '" + v_.predicate(d_.actions[k].predicate).name +
              "' binds a parameter or effect variable to '" + value +
              "', which is not a constant of the domain (in state " + describe(fluents) + ")");
    }
    row.push_back(*id);
  }
  if (number < 0) add_listed(k, effect_binding_, fluents);
}

// The outcomes of the effect trees, merged by successor state: the model holds one R(s, a, s'), so
// outcomes that reach one state with different rewards pay their expected reward (the values of
// every policy are unchanged; only the spread of the reward is lost).
void StateExpander::add_effect_outcomes(Fluents fluents, std::size_t k, const ConstantId* args,
                                        Expansion& e) {
  const ActionSchema& a = d_.actions[k];
  const std::size_t m = a.parameters.size();
  const AtomId action = action_id(a.predicate, {args, m});
  effect_binding_.assign(args, args + m + c_.program.effect_variables.at(k).size());
  effect_outcomes_.clear();
  effects_.outcomes(k, effect_binding_, action, effect_outcomes_);
  std::vector<std::tuple<FluentSet, double, double>> successors;  // s', reward, probability
  successors.reserve(effect_outcomes_.size());
  for (EffectOutcome& o : effect_outcomes_) {
    FluentSet next;
    apply(fluents, o.add, o.del, next);
    successors.emplace_back(std::move(next), o.reward, o.probability);
  }
  std::sort(successors.begin(), successors.end());
  for (std::size_t i = 0; i < successors.size();) {
    auto& [next, reward, probability] = successors[i];
    double total = probability, weighted = probability * reward;
    bool same_reward = true;
    std::size_t j = i + 1;
    for (; j < successors.size() && std::get<0>(successors[j]) == next; ++j) {
      total += std::get<2>(successors[j]);
      weighted += std::get<2>(successors[j]) * std::get<1>(successors[j]);
      same_reward = same_reward && std::get<1>(successors[j]) == reward;
    }
    const std::size_t begin = e.next_atoms.size();
    e.next_atoms.insert(e.next_atoms.end(), next.begin(), next.end());
    add_transition(e, action, begin, total, same_reward ? reward : weighted / total);
    i = j;
  }
}

}  // namespace rmdp::domain
