#include "rmdp/5_applications/transfer/policy_record.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>
#include <unordered_set>

#include "message_text.hpp"

namespace rmdp::transfer {

namespace {

using detail::in_quotes;
using detail::join_quoted;
using detail::state_where;

// The greedy set. Exact equality, as learn::sample_argmax breaks ties: the file's greedy set is
// then exactly the set the learner's greedy policy would draw from on the source task, and a
// reload (bit-exact values) recomputes the same set.
std::vector<std::string> argmax_set(const std::vector<ActionValue>& actions) {
  std::vector<std::string> out;
  if (actions.empty()) return out;
  double best = actions.front().q;
  for (const ActionValue& a : actions) best = std::max(best, a.q);
  for (const ActionValue& a : actions)
    if (a.q == best) out.push_back(a.action);
  return out;
}

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& reason) {
  throw PolicyFileError(file, reason);
}

/// The checks of one state entry `e`, the i-th of the record.
void validate_state(const StateEntry& e, std::size_t i, const std::filesystem::path& file) {
  const std::string where = state_where(i) + " (state " + in_quotes(e.state) + ")";
  std::unordered_set<std::string_view> actions;
  for (const ActionValue& a : e.actions) {
    if (a.action.empty()) fail(file, where + " has an action with an empty name");
    if (!actions.insert(a.action).second)
      fail(file, where + " lists action " + in_quotes(a.action) + " twice");
    if (!std::isfinite(a.q))
      fail(file, where + ": the q of action " + in_quotes(a.action) + " is not finite");
  }
  std::set<std::string> greedy;
  for (const std::string& g : e.greedy) {
    if (!actions.contains(g))
      fail(file, where + ": greedy action " + in_quotes(g) + " is not among its actions");
    if (!greedy.insert(g).second)
      fail(file, where + ": greedy action " + in_quotes(g) + " is given twice");
  }
  const std::vector<std::string> expected = argmax_set(e.actions);
  if (greedy != std::set<std::string>(expected.begin(), expected.end()))
    fail(file, where + ": the greedy set " + join_quoted(e.greedy) +
                   " is not the set of its actions with the maximal q, " + join_quoted(expected));
}

}  // namespace

PolicyFileError::PolicyFileError(std::filesystem::path file, std::string reason)
    : Error("policy file \"" + file.string() + "\": " + reason),
      file_(std::move(file)),
      reason_(std::move(reason)) {}

AbstractPolicyRecord make_policy_record(const abstraction::Abstraction& abstraction,
                                        const learn::QFunction& q_ab, std::string domain,
                                        std::vector<std::pair<std::string, std::string>> task) {
  if (q_ab.num_states() != abstraction.num_abstract_states() ||
      q_ab.num_actions() != abstraction.num_abstract_actions())
    throw std::invalid_argument(
        "make_policy_record: Q_ab is " + std::to_string(q_ab.num_states()) + " x " +
        std::to_string(q_ab.num_actions()) + ", the abstraction has " +
        std::to_string(abstraction.num_abstract_states()) + " abstract states and " +
        std::to_string(abstraction.num_abstract_actions()) + " abstract actions");
  // Linked abstract actions are named relative to their sigma's variables: the format keys actions
  // by name alone and cannot tell goToDoor(Y) of one sigma from goToDoor(Y) of another.
  if (abstraction.linked())
    throw std::invalid_argument(
        "make_policy_record: policy files (format versions 1 and 2) hold fresh-variable abstract "
        "actions "
        "only, not linked ones");
  AbstractPolicyRecord r;
  r.domain = std::move(domain);
  r.task = std::move(task);
  r.settings = abstraction.settings();
  r.states.reserve(abstraction.num_abstract_states());
  for (abstraction::AbstractStateId sigma = 0; sigma < abstraction.num_abstract_states(); ++sigma) {
    StateEntry e;
    e.state = abstraction.state_name(sigma);
    for (const abstraction::AbstractActionId alpha : abstraction.abstract_actions(sigma))
      e.actions.push_back({abstraction.action_name(alpha), q_ab(sigma, alpha)});
    e.greedy = argmax_set(e.actions);
    r.states.push_back(std::move(e));
  }
  return r;
}

void validate_policy_record(const AbstractPolicyRecord& r, const std::filesystem::path& file) {
  if (r.format_version < 1 || r.format_version > policy_file_version)
    fail(file, "format version " + std::to_string(r.format_version) +
                   " is not supported (this build reads 1 to " +
                   std::to_string(policy_file_version) + ")");
  if (r.domain.empty()) fail(file, "the domain name is empty");
  std::set<std::string_view> parameters;
  for (const auto& [name, value] : r.task)
    if (name.empty() || !parameters.insert(name).second)
      fail(file, "task parameter " + in_quotes(name) + " is empty or given twice");
  std::unordered_set<std::string_view> states;
  for (std::size_t i = 0; i < r.states.size(); ++i) {
    const StateEntry& e = r.states[i];
    if (e.state.empty()) fail(file, state_where(i) + " has an empty state name");
    if (!states.insert(e.state).second)
      fail(file, "duplicate state " + in_quotes(e.state) + " at " + state_where(i));
    validate_state(e, i, file);
  }
}

}  // namespace rmdp::transfer
