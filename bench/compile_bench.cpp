// Compilation speed: states compiled per second on a generated domain of about 10^4 and 10^5
// reachable states (--large 1000: 10^6), on one thread and on every core
// (CompileOptions::threads), and the growth of the cost per state between the two sizes (target:
// <= 1.5x). Every thread count compiles the same model; the benchmark checks the counts.
//
// The generated domain is a W x W grid: fluents x(i), y(j), a derived predicate, four moves with
// a slip outcome, static successor facts, a goal, a constraint and uniform b0 over one corner row.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "generated_domain.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall time (CompileStatistics::seconds) and the CPU time of the process (all threads) over the
// compilation: on a loaded machine the second shows what the work costs.
struct Figure {
  std::size_t states = 0, transitions = 0;
  double seconds = 0.0, cpu_seconds = 0.0;
  double per_state() const { return seconds / static_cast<double>(states); }
  double cpu_per_state() const { return cpu_seconds / static_cast<double>(states); }
};

// The fastest of `repetitions` compilations of `domain` on `threads` threads.
Figure measure(const rmdp::domain::Domain& domain, std::size_t threads, int repetitions) {
  rmdp::domain::CompileOptions options;
  options.threads = threads;
  options.max_states = 2'000'000;
  options.memory_budget = 0;
  Figure best{0, 0, 1e300, 1e300};
  for (int r = 0; r < repetitions; ++r) {
    const double cpu = process_cpu_seconds();
    const auto task = rmdp::domain::compile(domain, {}, options);
    const double used = process_cpu_seconds() - cpu;
    if (task.statistics.seconds < best.seconds)
      best = {task.statistics.states, task.statistics.transitions, task.statistics.seconds,
              best.cpu_seconds};
    best.cpu_seconds = std::min(best.cpu_seconds, used);
  }
  return best;
}

void print(const char* size, std::size_t threads, const Figure& f) {
  std::printf(
      "%s, %zu thread%s: %zu states in %.3f s: %.0f states/s (%.2f us/state); CPU %.3f s: %.0f "
      "states per CPU second\n",
      size, threads, threads == 1 ? "" : "s", f.states, f.seconds,
      static_cast<double>(f.states) / f.seconds, 1e6 * f.per_state(), f.cpu_seconds,
      static_cast<double>(f.states) / f.cpu_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmdp compile benchmark: states compiled per second at ~1e4 and ~1e5 states"};
  int small = 100, large = 317, repetitions = 3;
  std::vector<std::size_t> threads;
  app.add_option("--small", small, "grid width of the small domain (width^2 states)");
  app.add_option("--large", large, "grid width of the large domain");
  app.add_option("--repetitions", repetitions, "compilations per size; the fastest counts")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", threads,
                 "thread counts to measure (default: 1 and every core, "
                 "std::thread::hardware_concurrency())");
  CLI11_PARSE(app, argc, argv);
  if (threads.empty()) {
    threads.push_back(1);
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    if (cores > 1) threads.push_back(cores);
  }
  try {
    rmdp::kb::Engine::instance();  // started before the clocks run
    const auto domain_of = [](int width) {
      return rmdp::domain::check(
          rmdp::dsl::parse_text(rmdp::bench::generated_domain(width), "generated.rmdp"));
    };
    const rmdp::domain::Domain a = domain_of(small), b = domain_of(large);
    std::vector<Figure> first;  // per size, on threads.front()
    for (const auto& [name, domain] : {std::pair{"small", &a}, std::pair{"large", &b}}) {
      for (std::size_t t : threads) {
        const Figure f = measure(*domain, t, repetitions);
        print(name, t, f);
        if (t == threads.front())
          first.push_back(f);
        else if (f.states != first.back().states || f.transitions != first.back().transitions)
          throw std::runtime_error("the thread counts compiled different models");
      }
    }
    std::printf(
        "cost per state on %zu thread%s, large/small: %.2f in wall time, %.2f in CPU time "
        "(target <= 1.5)\n",
        threads.front(), threads.front() == 1 ? "" : "s",
        first[1].per_state() / first[0].per_state(),
        first[1].cpu_per_state() / first[0].cpu_per_state());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
