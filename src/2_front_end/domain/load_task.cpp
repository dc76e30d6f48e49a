#include "rmdp/2_front_end/domain/load_task.hpp"

#include <chrono>
#include <cstddef>
#include <string>
#include <utility>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::domain {
namespace {

std::string milliseconds_text(std::chrono::milliseconds ms) {
  return std::to_string(ms.count()) + " ms";
}

}  // namespace

void validate(const TaskSettings& settings) {
  const CompileOptions& c = settings.compile;
  if (c.time_limit.count() <= 0)
    throw SettingsError("CompileOptions::time_limit",
                        "must be positive, got " + milliseconds_text(c.time_limit));
  if (c.max_states < 1)
    throw SettingsError("CompileOptions::max_states", "must be at least 1, got 0");
  if (c.progress && c.progress_interval.count() <= 0)
    throw SettingsError("CompileOptions::progress_interval",
                        "must be positive, got " + milliseconds_text(c.progress_interval));
  if (!settings.confined) return;
  const confinement::Settings& limits = settings.confinement.confinement;
  constexpr std::size_t least_memory = std::size_t{64} << 20;
  if (limits.memory_limit_bytes < least_memory)
    throw SettingsError("confinement::Settings::memory_limit_bytes",
                        "must be at least 64 MiB (67108864 bytes), got " +
                            std::to_string(limits.memory_limit_bytes));
  if (limits.wall_clock_limit.count() <= 0)
    throw SettingsError("confinement::Settings::wall_clock_limit",
                        "must be positive, got " + milliseconds_text(limits.wall_clock_limit));
}

CompiledFile load_task(const std::string& path, const TaskSettings& settings) {
  validate(settings);
  validate(settings.ppddl, path);
  if (settings.confined)
    return compile_file_confined(path, settings.parameters, settings.compile, settings.confinement,
                                 settings.ppddl);
  if (!kb::Engine::prolog_initialised()) kb::Engine::initialise(settings.confinement.engine);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Domain domain = load_domain(path, settings.ppddl, settings.parameters);
  const auto loaded = Clock::now();
  CompiledTask task = compile(domain, settings.parameters, settings.compile);
  const auto done = Clock::now();
  return CompiledFile{std::move(domain), std::move(task),
                      std::chrono::duration<double>(loaded - start).count(),
                      std::chrono::duration<double>(done - loaded).count()};
}

}  // namespace rmdp::domain
