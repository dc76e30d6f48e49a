#pragma once
// An explicit MDP built in plain C++ for the reference computations of the PPDDL domains'
// tests: breadth-first search from the problem's initial state over a hand-written transition
// function, then V* and MAXPROB by value iteration. Nothing here uses rmdp, so that the figures
// it gives are independent of the front end, the compiler and the evaluation module.

#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace rmdp::test {

/// One successor of a ground action: the next state (its index), T and the transition's reward
/// (what the action's effects pay plus the goal reward on entering a goal).
struct ReferenceOutcome {
  std::size_t next = 0;
  double probability = 0.0;
  double reward = 0.0;
};

/// A state is known by its key: the sorted, space-separated list of its fluent atoms, written as
/// rmdp writes them after the PPDDL names are lowered (`vehicle_at(l_1_1)`, `not_flattire`).
struct ReferenceMdp {
  std::vector<std::string> keys;
  std::unordered_map<std::string, std::size_t> index;
  std::vector<bool> goal;
  /// Per state: each applicable ground action (`move_car(l_1_1,l_1_2)`) with its successors,
  /// identical (next, reward) successors merged. Empty for goal states (absorbing) and dead ends.
  std::vector<std::map<std::string, std::vector<ReferenceOutcome>>> actions;
  std::size_t initial = 0;
  double discount = 0.95;

  std::size_t dead_ends() const;
  std::size_t goal_states() const;
};

/// `x` with six significant digits, as docs/ppddl.md's table of the shipped domains shows it.
std::string six_digits(double x);

/// Joins atoms into a state key (sorted).
std::string make_state_key(std::vector<std::string> atoms);

/// A ground action's outcomes as the dynamics list them: next state, probability, reward.
template <typename S>
struct Branch {
  S next;
  double probability;
  double reward;
};

/// Breadth-first search from `initial` over `dynamics`, which provides
///   std::string key(const S&); bool goal(const S&);
///   std::vector<std::pair<std::string, std::vector<Branch<S>>>> actions(const S&);
/// Goal states are not expanded (the episode ends on entry); zero-probability branches vanish.
template <typename S, typename Dynamics>
ReferenceMdp explore(const Dynamics& dynamics, const S& initial, double discount) {
  ReferenceMdp m;
  m.discount = discount;
  std::deque<S> queue;
  const auto visit = [&](const S& s) {
    std::string key = dynamics.key(s);
    const auto [it, fresh] = m.index.emplace(key, m.keys.size());
    if (fresh) {
      m.keys.push_back(std::move(key));
      m.goal.push_back(dynamics.goal(s));
      m.actions.emplace_back();
      queue.push_back(s);
    }
    return it->second;
  };
  m.initial = visit(initial);
  while (!queue.empty()) {
    const S s = queue.front();
    queue.pop_front();
    const std::size_t i = m.index.at(dynamics.key(s));
    if (m.goal[i]) continue;
    for (const auto& [name, branches] : dynamics.actions(s)) {
      std::map<std::pair<std::size_t, double>, double> merged;
      for (const Branch<S>& b : branches)
        if (b.probability > 0.0) merged[{visit(b.next), b.reward}] += b.probability;
      std::vector<ReferenceOutcome> outcomes;
      for (const auto& [next_reward, p] : merged)
        outcomes.push_back({next_reward.first, p, next_reward.second});
      m.actions[i].emplace(name, std::move(outcomes));
    }
  }
  return m;
}

/// V*(s) for every state: V = 0 in goals and dead ends, Bellman backups until the change is
/// below 1e-13.
std::vector<double> reference_values(const ReferenceMdp& m);

/// MAXPROB(s): the largest probability over policies of ever reaching a goal from s
/// (undiscounted), as the least fixed point of P = max_a sum T P with P = 1 in goals, iterated
/// from 0 until the change is below 1e-14.
std::vector<double> reference_maxprob(const ReferenceMdp& m);

/// The probability of ever reaching a goal from the initial state when following `policy`, which
/// names a ground action for a state key (an action not applicable there, or "", stops the
/// episode as a failure).
double reference_policy_success(const ReferenceMdp& m,
                                const std::function<std::string(const std::string&)>& policy);

}  // namespace rmdp::test
