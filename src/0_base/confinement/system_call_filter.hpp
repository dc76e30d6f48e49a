#pragma once
// The seccomp filter of a confined child: the calls it refuses, and the SIGSYS handler that names a
// refused call to the parent (a result frame) and makes it fail with EPERM.

namespace rmdp::confinement::detail {

/// Installs the SIGSYS handler and unblocks SIGSYS in the calling thread.
void trap_denied_calls();

/// Loads the filter (PR_SET_NO_NEW_PRIVS must be set). Ends the child through setup_failed when
/// libseccomp refuses a rule.
void load_system_call_filter();

}  // namespace rmdp::confinement::detail
