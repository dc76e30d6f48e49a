// Memory of a compiled task: the bytes per state a TabularRmdp compiled from the taxi-like domain
// (generated_taxi.hpp) holds after compilation (target: <= 700), and the peak resident memory per
// state during the compilation. One compilation per process, so that the peak is its own.
//
// Held after compilation, three ways: the model's own accounting (TabularRmdp::memory_bytes(),
// arrays by capacity and both Herbrand bases), the bytes malloc has handed out (glibc mallinfo2,
// after minus before) and the resident memory (after minus before, both after malloc_trim). The
// peak: the highest resident memory during the compilation (VmHWM, reset before it through
// /proc/self/clear_refs) minus the resident memory before it. A tiny compilation first starts the
// Prolog engine, whose own memory is thus not counted.

#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "generated_taxi.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/task_codec.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace {

std::uint64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

// VmHWM, the peak resident memory since the last reset_peak().
std::uint64_t peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

bool reset_peak() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  return static_cast<bool>(clear.flush());
}

std::uint64_t malloc_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

rmdp::domain::Domain taxi(int width, int passengers) {
  return rmdp::domain::check(
      rmdp::dsl::parse_text(rmdp::bench::generated_taxi(width, passengers), "taxi.rmdp"));
}

double per(std::int64_t bytes, std::size_t states) {
  return static_cast<double>(bytes) / static_cast<double>(states);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmdp compile memory benchmark: bytes per state of a compiled taxi-like task"};
  int width = 12, passengers = 4;
  std::string file;
  rmdp::domain::CompileOptions options;
  app.add_option("--width", width, "grid width W (W^2 * 3^P states)")->check(CLI::Range(2, 1000));
  app.add_option("--passengers", passengers, "passengers P")->check(CLI::Range(1, 12));
  app.add_option("--file", file, "a .rmdp domain (its default task) instead of the taxi");
  app.add_option("--max-states", options.max_states, "CompileOptions::max_states");
  app.add_option("--memory-budget", options.memory_budget,
                 "CompileOptions::memory_budget in bytes (0: no check)");
  CLI11_PARSE(app, argc, argv);
  try {
    const rmdp::domain::Domain domain =
        file.empty() ? taxi(width, passengers) : rmdp::domain::check(rmdp::dsl::parse_file(file));
    rmdp::domain::compile(taxi(2, 1));  // starts the engine
    malloc_trim(0);
    const std::uint64_t malloc_before = malloc_bytes(), resident_before = resident_bytes();
    const bool peak_known = reset_peak();
    const double start = rmdp::bench::now_seconds(false);
    const rmdp::domain::CompiledTask task = rmdp::domain::compile(domain, {}, options);
    const double seconds = rmdp::bench::now_seconds(false) - start;
    const std::uint64_t peak = peak_resident_bytes();
    // What the confined compile's child does next: encode the task and append it to its reply.
    std::uint64_t encoded_size = 0, peak_encoded = 0;
    {
      std::string reply(17, '\0');
      reply += rmdp::domain::encode(domain, task);
      encoded_size = reply.size();
      peak_encoded = peak_resident_bytes();
    }
    malloc_trim(0);
    const auto malloc_held = static_cast<std::int64_t>(malloc_bytes() - malloc_before);
    const auto resident_held = static_cast<std::int64_t>(resident_bytes() - resident_before);
    const rmdp::model::TabularRmdp& m = task.model;
    const std::size_t n = m.num_states();
    std::size_t atoms = 0;
    for (rmdp::StateId s = 0; s < n; ++s) atoms += m.state_description(s).size();
    const std::string name =
        file.empty() ? "taxi " + std::to_string(width) + "x" + std::to_string(passengers) : file;
    std::printf("%s: %zu states, %zu atoms, %zu ground actions, %zu pairs, %zu transitions\n",
                name.c_str(), n, atoms, m.num_actions(), m.num_pairs(), m.num_transitions());
    std::printf("compile: %.3f s CPU, %.2f us/state\n", seconds,
                1e6 * seconds / static_cast<double>(n));
    std::printf(
        "held after compilation, bytes per state: %.0f by TabularRmdp::memory_bytes(), "
        "%.0f by malloc, %.0f resident (target <= 700)\n",
        per(static_cast<std::int64_t>(m.memory_bytes()), n), per(malloc_held, n),
        per(resident_held, n));
    if (peak_known)
      std::printf(
          "peak with the task encoded as the confined child sends it (%.0f bytes per "
          "state): %.0f bytes per state\n",
          per(static_cast<std::int64_t>(encoded_size), n),
          per(static_cast<std::int64_t>(peak_encoded - resident_before), n));
    if (peak_known)
      std::printf(
          "peak during compilation, bytes per state: %.0f resident above the start "
          "(%llu bytes; CompileMemoryModel says %llu)\n",
          per(static_cast<std::int64_t>(peak - resident_before), n),
          static_cast<unsigned long long>(peak - resident_before),
          static_cast<unsigned long long>(
              rmdp::domain::CompileMemoryModel::estimate(n, atoms, m.num_transitions())));
    else
      std::printf("peak during compilation: unknown (/proc/self/clear_refs not writable)\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
