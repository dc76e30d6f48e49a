// Compilation of a PPDDL domain against the same domain written in the DSL (the text `rmdp
// translate` writes for it): parse, lower (PPDDL only), check and compile each, alternately, and
// report the ratio of the medians (target: PPDDL / .rmdp <= 1.2). Both sides compile the same
// domain model, so the ratio measures what reading PPDDL costs beyond reading the DSL, and what
// the lowering's placement of the parameters' type guards saves: the .rmdp text has the
// precondition alone, which the DSL compiles with the guards first (docs/ppddl.md, grounding).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/dsl/printer.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

namespace {

struct Run {
  double seconds = 0.0;
  std::size_t states = 0;
  std::size_t transitions = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename Load>
Run measure(Load load, bool wall_clock, std::size_t threads) {
  const double start = rmdp::bench::now_seconds(wall_clock);
  const rmdp::domain::Domain domain = rmdp::domain::check(load());
  rmdp::domain::CompileOptions options;
  options.threads = threads;
  const rmdp::domain::CompiledTask task = rmdp::domain::compile(domain, {}, options);
  const double seconds = rmdp::bench::now_seconds(wall_clock) - start;
  return {seconds, task.model.num_states(), task.model.num_transitions()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmdp PPDDL compile benchmark: a PPDDL domain against its .rmdp translation"};
  const std::filesystem::path dir = std::filesystem::path{RMDP_SOURCE_DIR} / "domains" / "ppddl";
  std::string domain_file = (dir / "elevators" / "domain.pddl").string();
  std::string problem_file = (dir / "elevators" / "p02.pddl").string();
  int repetitions = 5;
  bool wall_clock = false;
  std::size_t threads = 0;
  app.add_option("--domain", domain_file, "the PPDDL domain file");
  app.add_option("--problem", problem_file, "the PPDDL problem file (\"\": the domain file's)");
  app.add_option("--repetitions", repetitions, "timed compilations per side, alternating")
      ->check(CLI::PositiveNumber);
  app.add_flag("--wall", wall_clock, "time by the wall clock instead of the thread's CPU time");
  app.add_option("--threads", threads,
                 "threads compiling each side (CompileOptions::threads; 0: one per core); the "
                 "CPU time is the calling thread's, the whole compilation's only with 1");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto from_ppddl = [&] { return rmdp::ppddl::load(domain_file, problem_file); };
    const std::string rmdp_text = rmdp::dsl::print(from_ppddl());
    const auto from_rmdp = [&] { return rmdp::dsl::parse_text(rmdp_text, "translated.rmdp"); };
    // One untimed compilation of each side first (the Prolog engine starts on the first).
    const Run first_ppddl = measure(from_ppddl, wall_clock, threads);
    const Run first_rmdp = measure(from_rmdp, wall_clock, threads);
    if (first_ppddl.states != first_rmdp.states ||
        first_ppddl.transitions != first_rmdp.transitions) {
      std::printf(
          "WARNING: the two sides compile different models (%zu/%zu states, %zu/%zu "
          "transitions)\n",
          first_ppddl.states, first_rmdp.states, first_ppddl.transitions, first_rmdp.transitions);
      return 1;
    }
    std::vector<double> ppddl, rmdp;
    for (int r = 0; r < repetitions; ++r) {
      ppddl.push_back(measure(from_ppddl, wall_clock, threads).seconds);
      rmdp.push_back(measure(from_rmdp, wall_clock, threads).seconds);
    }
    const double a = median(ppddl), b = median(rmdp);
    std::printf(
        "domain: %s\nproblem: %s\n%zu states, %zu transitions; median of %d (%s time)\n",
        domain_file.c_str(), problem_file.empty() ? "(in the domain file)" : problem_file.c_str(),
        first_ppddl.states, first_ppddl.transitions, repetitions, wall_clock ? "wall" : "CPU");
    std::printf("ppddl: %.3f s (%.2f us/state)\n", a,
                1e6 * a / static_cast<double>(first_ppddl.states));
    std::printf("rmdp:  %.3f s (%.2f us/state)\n", b,
                1e6 * b / static_cast<double>(first_ppddl.states));
    std::printf("ratio ppddl/rmdp: %.2f (target <= 1.2)\n", a / b);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rmdp_ppddl_compile_bench: %s\n", e.what());
    return 1;
  }
}
