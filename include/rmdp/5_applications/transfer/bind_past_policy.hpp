#pragma once
// A policy record bound to a target task: the learner's past policy pi_past (Algorithm 4), matched
// to the target's abstraction by the printed names of sigma and alpha.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"

namespace rmdp::transfer {

/// What binding a record to a target task found.
struct BindStatistics {
  std::size_t file_states = 0;     ///< entries in the file
  std::size_t matched_states = 0;  ///< entries whose sigma is a sigma of the target
  std::size_t known_states = 0;    ///< target sigmas with a non-empty bound greedy set
  std::size_t absent_states = 0;   ///< target sigmas for which the policy has no advice
  std::size_t dropped_actions =
      0;  ///< greedy alphas of matched entries that are not in the target's A_ab
};

/// A bound past policy and what binding found.
struct BoundPastPolicy {
  agents::PastPolicy policy;
  BindStatistics statistics;
};

/// Matches `record` to `target` by the printed names of sigma and alpha: for each target sigma the
/// ids of the greedy alphas the record names for it. A greedy alpha that parses in the target
/// vocabulary but is not an abstract action of the target task has no id: it is dropped (counted
/// in BindStatistics::dropped_actions); a sigma left with none is absent. The policy's label is
/// the file name and the source task, `goalA.policy.json (goal=c14)`.
///
/// Throws PolicyFileError naming `source_for_messages` when the record is invalid
/// (validate_policy_record), the target uses linked abstract actions, the record's domain is not
/// `target_domain`, its abstraction settings differ from target.settings() (abstracted types,
/// left-out predicates, semantics; see docs/policy-files.md), or a name that is not one of the
/// target's names uses an unknown predicate or constant, is ill-formed, or is not in canonical
/// form.
BoundPastPolicy bind_past_policy(const AbstractPolicyRecord& record,
                                 const abstraction::Abstraction& target,
                                 std::string_view target_domain,
                                 const std::filesystem::path& source_for_messages);

/// load_policy_file(file) then bind_past_policy().
BoundPastPolicy load_past_policy(const std::filesystem::path& file,
                                 const abstraction::Abstraction& target,
                                 std::string_view target_domain);

/// load_past_policy for each file, in order: the np past policies of Algorithm 4.
std::vector<agents::PastPolicy> load_past_policies(std::span<const std::filesystem::path> files,
                                                   const abstraction::Abstraction& target,
                                                   std::string_view target_domain);

}  // namespace rmdp::transfer
