#pragma once
// Abstract policy files: an abstract policy pi_ab and its Q_ab learned on one task, saved so that
// another task of the same domain can use it as a past policy pi_past (Section 4, Algorithm 4).
// The format is documented in docs/policy-files.md. Plain data only: the JSON library stays in the
// sources.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::transfer {

/// The format tag and the only version this build writes; it reads versions 1..policy_file_version.
inline constexpr const char* policy_file_format = "rmdp-abstract-policy";
inline constexpr int policy_file_version = 1;

/// A policy file that cannot be read, written or used for a target task: bad JSON, a missing or
/// ill-typed field, a non-finite Q_ab value, a duplicate sigma, an inconsistent greedy set, a newer
/// format version, another domain or abstraction setting, a name with an unknown predicate or
/// constant. what() is `policy file "PATH": REASON`.
class PolicyFileError : public Error {
 public:
  PolicyFileError(std::filesystem::path file, std::string reason);
  const std::filesystem::path& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path file_;
  std::string reason_;
};

/// One explored abstract action alpha of a sigma and its value Q_ab(sigma, alpha).
struct ActionValue {
  std::string action;  ///< printed alpha, `goToDoorAppGoal(X)`
  double q = 0.0;
  friend bool operator==(const ActionValue&, const ActionValue&) = default;
};

/// What the file says about one abstract state sigma: pi_ab(sigma) as the greedy set
/// argmax_alpha Q_ab(sigma, alpha) (Section 3.2) together with the values it was taken from.
struct StateEntry {
  std::string state;                 ///< printed sigma, `inRoom(X) ∧ seeDoor(Y) ∧ nearGoal`
  std::vector<ActionValue> actions;  ///< the abstract actions of sigma in the source task
  std::vector<std::string>
      greedy;  ///< the actions whose q equals the maximum exactly, in list order
  friend bool operator==(const StateEntry&, const StateEntry&) = default;
};

/// The content of a policy file: an abstract policy learned on one task (Section 3.3 / 4) and what
/// it is valid for (domain, abstraction settings), plus the source task's parameters as a record.
struct AbstractPolicyRecord {
  int format_version = policy_file_version;
  std::string domain;
  std::vector<std::pair<std::string, std::string>> task;  ///< the source task's parameters
  abstraction::AbstractionSettings settings;
  /// One per sigma of the source task; make_policy_record lists them in the source's id order
  /// (bytewise name order), a loaded record keeps the file's order.
  std::vector<StateEntry> states;
};

/// The record of the abstract policy greedy in `q_ab` over `abstraction` (Q_ab is
/// |S_ab| x |A_ab|; only Q_ab(sigma, alpha) with alpha in abstract_actions(sigma) is read). A sigma
/// without abstract actions (all its members are goals) is listed with no actions and no greedy
/// set. Throws std::invalid_argument when q_ab's shape is not |S_ab| x |A_ab|.
AbstractPolicyRecord make_policy_record(const abstraction::Abstraction& abstraction,
                                        const learn::QFunction& q_ab, std::string domain,
                                        std::vector<std::pair<std::string, std::string>> task);

/// Throws PolicyFileError (naming `file_for_messages`) unless `record` is one that
/// load_policy_file() would return: a supported version, a non-empty domain, no duplicate sigma or
/// alpha within a sigma, finite q values, and greedy the exact argmax set of each sigma's actions.
void validate_policy_record(const AbstractPolicyRecord& record,
                            const std::filesystem::path& file_for_messages);

/// Validates `record`, then writes it atomically (write_file_atomically): on any failure
/// `file` is left as it was and no temporary stays behind. Throws PolicyFileError.
void save_policy_file(const AbstractPolicyRecord& record, const std::filesystem::path& file);

/// Reads and validates a whole file: either everything or a PolicyFileError, never a partial
/// record. Names are not checked against a vocabulary here (see PastPolicy::bind).
AbstractPolicyRecord load_policy_file(const std::filesystem::path& file);

/// What binding a record to a target task found.
struct BindStatistics {
  std::size_t file_states = 0;     ///< entries in the file
  std::size_t matched_states = 0;  ///< entries whose sigma is a sigma of the target
  std::size_t known_states = 0;    ///< target sigmas with a non-empty bound greedy set
  std::size_t absent_states = 0;   ///< target sigmas for which the policy has no advice
  std::size_t dropped_actions =
      0;  ///< greedy alphas of matched entries that are not in the target's A_ab
};

/// A past abstract policy pi_past of Algorithm 4 bound to a target task's abstraction: for each
/// target sigma, the ids of the greedy alphas the file names for it (CSR arrays), or nothing.
///
/// The learner draws pi_past(sigma) uniformly from greedy(sigma) and grounds it with
/// Abstraction::grounding (which falls back to A^s when the alpha is not instantiable in s); for a
/// sigma the policy does not know it acts uniformly at random. A greedy alpha that parses in the
/// target vocabulary but is not an abstract action of the target task has no id: it is dropped
/// (counted in BindStatistics::dropped_actions); a sigma left with none is absent.
class PastPolicy {
 public:
  /// Matches the record to `target` by the printed names of sigma and alpha. Throws
  /// PolicyFileError naming `source_for_messages` when the record's domain is not `target_domain`,
  /// its abstraction settings differ from target.settings() (abstracted types, left-out
  /// predicates, semantics; see docs/policy-files.md), or a name that is not one of the target's
  /// names uses an unknown predicate or constant, is ill-formed, or is not in canonical form.
  static PastPolicy bind(const AbstractPolicyRecord& record, const abstraction::Abstraction& target,
                         std::string_view target_domain,
                         const std::filesystem::path& source_for_messages);

  /// load_policy_file(file) then bind().
  static PastPolicy load(const std::filesystem::path& file, const abstraction::Abstraction& target,
                         std::string_view target_domain);

  /// A policy given directly by its greedy sets: `greedy[sigma]` for every sigma of the task (empty
  /// = unknown), e.g. one learned in the same process. Throws std::invalid_argument when an id is
  /// not below num_abstract_actions.
  PastPolicy(std::string label,
             const std::vector<std::vector<abstraction::AbstractActionId>>& greedy,
             std::size_t num_abstract_actions);

  /// Number of target sigmas (the size of the CSR index).
  std::size_t num_states() const { return offset_.size() - 1; }
  /// True when the policy names at least one target alpha for sigma (sigma < num_states()).
  bool knows(abstraction::AbstractStateId sigma) const {
    return offset_[sigma + 1] != offset_[sigma];
  }
  /// pi_past(sigma) as the set of tied greedy alphas, increasing; empty when !knows(sigma).
  /// sigma < num_states(), unchecked: this is the learner's inner loop.
  std::span<const abstraction::AbstractActionId> greedy(abstraction::AbstractStateId sigma) const {
    return {action_.data() + offset_[sigma], offset_[sigma + 1] - offset_[sigma]};
  }
  std::size_t known_states() const { return statistics_.known_states; }
  const BindStatistics& statistics() const { return statistics_; }

  /// The file name and the source task, `goalA.policy.json (goal=c14)`, for reports.
  const std::string& label() const { return label_; }
  const std::vector<std::pair<std::string, std::string>>& source_task() const {
    return source_task_;
  }

 private:
  PastPolicy() = default;

  std::vector<std::size_t> offset_{0};
  std::vector<abstraction::AbstractActionId> action_;
  BindStatistics statistics_;
  std::string label_;
  std::vector<std::pair<std::string, std::string>> source_task_;
};

/// PastPolicy::load for each file, in order: the np past policies of Algorithm 4.
std::vector<PastPolicy> load_past_policies(std::span<const std::filesystem::path> files,
                                           const abstraction::Abstraction& target,
                                           std::string_view target_domain);

}  // namespace rmdp::transfer
