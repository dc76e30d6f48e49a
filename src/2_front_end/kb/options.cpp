// Bounds of the engine's limits.  See options.hpp.
#include "rmdp/2_front_end/kb/options.hpp"

#include <unistd.h>

#include <sstream>
#include <stdexcept>

namespace rmdp::kb {
namespace {

std::size_t physical_memory() {
  static const std::size_t bytes = [] {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page)
                                 : std::numeric_limits<std::size_t>::max();
  }();
  return bytes;
}

std::string seconds_text(std::chrono::milliseconds ms) {
  std::ostringstream os;
  os << static_cast<double>(ms.count()) / 1000.0 << " s";
  return os.str();
}

// `zero_allowed`: 0 turns the limit off (per query only).
void check_time_limit(const char* setting, std::chrono::milliseconds t, bool zero_allowed) {
  if ((zero_allowed ? t.count() >= 0 : t.count() > 0) && t <= kMaxTimeLimit) return;
  throw std::invalid_argument(std::string(setting) + " must be " +
                              (zero_allowed ? "0 (no limit) or a positive" : "a positive") +
                              " number of seconds, at most " + seconds_text(kMaxTimeLimit) +
                              " (got " + seconds_text(t) + ")");
}

void check_stack_limit(const char* setting, std::size_t bytes) {
  if (bytes >= kMinStackLimit && bytes <= physical_memory()) return;
  std::ostringstream os;
  os << setting << " must be at least " << (kMinStackLimit >> 20)
     << " MB and at most the physical memory (" << (physical_memory() >> 20) << " MB); got "
     << bytes << " bytes";
  throw std::invalid_argument(os.str());
}

}  // namespace

void validate(const EngineOptions& options) {
  check_time_limit("time_limit", options.time_limit, false);
  check_stack_limit("stack_limit", options.stack_limit_bytes);
  check_time_limit("unresponsive_after", options.unresponsive_after, false);
}

void validate(const QueryOptions& options) {
  if (options.time_limit) check_time_limit("time_limit", *options.time_limit, true);
  if (options.stack_limit_bytes) check_stack_limit("stack_limit", *options.stack_limit_bytes);
}

}  // namespace rmdp::kb
