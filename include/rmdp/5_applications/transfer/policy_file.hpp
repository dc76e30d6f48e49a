#pragma once
// Abstract policy files: a policy record saved on one task so that another task of the same domain
// can use it as a past policy pi_past (Section 4, Algorithm 4; bind_past_policy.hpp). The format is
// documented in docs/policy-files.md. The JSON library stays in the sources.

#include <filesystem>
#include <string>

#include "rmdp/5_applications/transfer/policy_record.hpp"

namespace rmdp::transfer {

/// Validates `record`, then writes it atomically (write_file_atomically): on any failure
/// `file` is left as it was and no temporary stays behind. Throws PolicyFileError.
void save_policy_file(const AbstractPolicyRecord& record, const std::filesystem::path& file);

/// Validates `record` and returns the text save_policy_file writes, byte for byte, for callers
/// that publish the file themselves (a study's run folder). Throws PolicyFileError naming
/// `file_for_messages`.
std::string policy_file_text(const AbstractPolicyRecord& record,
                             const std::filesystem::path& file_for_messages);

/// Reads and validates a whole file: either everything or a PolicyFileError, never a partial
/// record. Names are not checked against a vocabulary here (see bind_past_policy).
AbstractPolicyRecord load_policy_file(const std::filesystem::path& file);

}  // namespace rmdp::transfer
