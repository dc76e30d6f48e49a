#pragma once
// The content of an abstract policy file: an abstract policy pi_ab and its Q_ab learned on one
// task, as plain data, and the invariants every record read or written satisfies. The file format
// is documented in docs/policy-files.md; reading and writing are in policy_file.hpp.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::transfer {

/// The format tag and the only version this build writes; it reads versions 1..policy_file_version.
inline constexpr const char* policy_file_format = "rmdp-abstract-policy";
inline constexpr int policy_file_version = 2;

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

}  // namespace rmdp::transfer
