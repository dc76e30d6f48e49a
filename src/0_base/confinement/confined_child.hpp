#pragma once
// The child side of run_confined: confine the process, run the work, send its result.

#include <functional>
#include <string>

#include "rmdp/0_base/confinement/confinement.hpp"

namespace rmdp::confinement::detail {

/// In a freshly forked child: moves the pipes into place, sets the resource limits, traps and
/// filters system calls, runs `work` and writes its result (or its exception) as the final frame,
/// then leaves with _exit. Never returns.
[[noreturn]] void run_child(const std::function<std::string()>& work, int result_write,
                            int output_write, const Settings& settings);

}  // namespace rmdp::confinement::detail
