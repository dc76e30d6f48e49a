#include "rmdp/5_applications/transfer/bind_past_policy.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include "message_text.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"

namespace rmdp::transfer {

namespace {

namespace fs = std::filesystem;
using detail::in_quotes;
using detail::join_quoted;

[[noreturn]] void fail(const fs::path& file, const std::string& reason) {
  throw PolicyFileError(file, reason);
}

// ---------------------------------------------------------------------------------------------
// Settings: those that define S_ab and the printed names must match between file and target.

/// The settings as compared: type and predicate lists as sorted sets (their order means nothing).
struct ComparedSettings {
  std::optional<std::vector<std::string>> abstracted_types;
  std::vector<std::string> left_out_predicates;
  abstraction::Semantics semantics;
  friend bool operator==(const ComparedSettings&, const ComparedSettings&) = default;
};

std::vector<std::string> sorted_set(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

ComparedSettings compared(const abstraction::AbstractionSettings& s) {
  ComparedSettings c{std::nullopt, sorted_set(s.left_out_predicates), s.semantics};
  if (s.abstracted_types) c.abstracted_types = sorted_set(*s.abstracted_types);
  return c;
}

std::string describe(const ComparedSettings& c) {
  return std::string("abstracted types ") +
         (c.abstracted_types ? join_quoted(*c.abstracted_types) : "all") +
         ", left-out predicates " + join_quoted(c.left_out_predicates) + ", semantics " +
         abstraction::to_string(c.semantics);
}

/// The record is one for the target's domain and abstraction settings.
void check_compatible(const AbstractPolicyRecord& record, const abstraction::Abstraction& target,
                      std::string_view target_domain, const fs::path& source) {
  if (target.linked())
    fail(source,
         "the target task uses linked abstract actions (AbstractionSettings::action_variables = "
         "linked); policy files of format versions 1 and 2 hold fresh-variable abstract actions "
         "only");
  if (record.domain != target_domain)
    fail(source, "written for domain " + in_quotes(record.domain) +
                     ", the target task is of domain " + in_quotes(target_domain));
  const ComparedSettings file_settings = compared(record.settings),
                         target_settings = compared(target.settings());
  if (file_settings != target_settings)
    fail(source, "written with other abstraction settings (" + describe(file_settings) +
                     ") than the target's (" + describe(target_settings) + ")");
}

// ---------------------------------------------------------------------------------------------
// Names of the file that the target does not have must still be names over the target's
// vocabulary, in the canonical printed form the abstraction uses. A name the target has is valid
// by construction (it is the target's own), so only the others are parsed.

void check_foreign_state(const std::string& name, const model::Vocabulary& vocabulary,
                         const fs::path& source) {
  std::string canonical;
  try {
    canonical =
        abstraction::to_string(abstraction::canonical_form(
                                   abstraction::parse_abstract_state(name, vocabulary), vocabulary),
                               vocabulary);
  } catch (const abstraction::AbstractionError& e) {
    fail(source, "state " + in_quotes(name) + " does not fit the target task: " + e.what());
  }
  if (canonical != name)
    fail(source, "state " + in_quotes(name) +
                     " is not in canonical form (the abstraction prints it " +
                     in_quotes(canonical) + ")");
}

void check_foreign_action(const std::string& name, const model::Vocabulary& vocabulary,
                          const fs::path& source) {
  std::string canonical;
  try {
    canonical =
        abstraction::to_string(abstraction::parse_abstract_action(name, vocabulary), vocabulary);
  } catch (const abstraction::AbstractionError& e) {
    fail(source, "action " + in_quotes(name) + " does not fit the target task: " + e.what());
  }
  if (canonical != name)
    fail(source, "action " + in_quotes(name) +
                     " is not in canonical form (the abstraction prints it " +
                     in_quotes(canonical) + ")");
}

std::string make_label(const fs::path& source,
                       const std::vector<std::pair<std::string, std::string>>& task) {
  std::string label = source.filename().string();
  if (task.empty()) return label;
  label += " (";
  for (std::size_t i = 0; i < task.size(); ++i)
    label += (i ? ", " : "") + task[i].first + "=" + task[i].second;
  return label + ")";
}

}  // namespace

BoundPastPolicy bind_past_policy(const AbstractPolicyRecord& record,
                                 const abstraction::Abstraction& target,
                                 std::string_view target_domain, const fs::path& source) {
  validate_policy_record(record, source);
  check_compatible(record, target, target_domain, source);

  const model::Vocabulary& vocabulary = target.vocabulary();
  const std::size_t n = target.num_abstract_states();
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::vector<std::size_t> entry_of(n, none);
  // alpha name -> target id (nullopt: valid over the vocabulary, but not an abstract action of the
  // target). Few distinct names: each is looked up (and, if foreign, parsed) once.
  std::unordered_map<std::string_view, std::optional<abstraction::AbstractActionId>> alpha_of;

  BindStatistics statistics;
  statistics.file_states = record.states.size();
  for (std::size_t i = 0; i < record.states.size(); ++i) {
    const StateEntry& e = record.states[i];
    const std::optional<abstraction::AbstractStateId> sigma = target.find_state(e.state);
    if (sigma) {
      entry_of[*sigma] = i;
      ++statistics.matched_states;
    } else {
      check_foreign_state(e.state, vocabulary, source);
    }
    for (const ActionValue& a : e.actions) {
      if (alpha_of.contains(a.action)) continue;
      const std::optional<abstraction::AbstractActionId> alpha = target.find_action(a.action);
      if (!alpha) check_foreign_action(a.action, vocabulary, source);
      alpha_of.emplace(a.action, alpha);
    }
  }

  std::vector<std::vector<abstraction::AbstractActionId>> greedy(n);
  for (std::size_t sigma = 0; sigma < n; ++sigma)
    if (entry_of[sigma] != none)
      for (const std::string& g : record.states[entry_of[sigma]].greedy) {
        if (const std::optional<abstraction::AbstractActionId> alpha = alpha_of.at(g))
          greedy[sigma].push_back(*alpha);
        else
          ++statistics.dropped_actions;
      }
  agents::PastPolicy policy(make_label(source, record.task), greedy, target.num_abstract_actions(),
                            record.task);
  statistics.known_states = policy.known_states();
  statistics.absent_states = n - statistics.known_states;
  return {std::move(policy), statistics};
}

BoundPastPolicy load_past_policy(const fs::path& file, const abstraction::Abstraction& target,
                                 std::string_view target_domain) {
  return bind_past_policy(load_policy_file(file), target, target_domain, file);
}

std::vector<agents::PastPolicy> load_past_policies(std::span<const fs::path> files,
                                                   const abstraction::Abstraction& target,
                                                   std::string_view target_domain) {
  std::vector<agents::PastPolicy> out;
  out.reserve(files.size());
  for (const fs::path& f : files) out.push_back(load_past_policy(f, target, target_domain).policy);
  return out;
}

}  // namespace rmdp::transfer
