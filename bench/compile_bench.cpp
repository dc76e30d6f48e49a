// Compilation speed: states compiled per second on a generated domain of about 10^4 and 10^5
// reachable states, and the growth of the cost per state between the two (target: <= 1.5x).
//
// The generated domain is a W x W grid: fluents x(i), y(j), a derived predicate, four moves with
// a slip outcome, static successor facts, a goal, a constraint and uniform b0 over one corner row.

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "generated_domain.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace {

struct Figure {
  std::size_t states;
  double seconds;
};

Figure measure(int width, int repetitions) {
  const std::string text = rmdp::bench::generated_domain(width);
  const rmdp::domain::Domain domain =
      rmdp::domain::check(rmdp::dsl::parse_text(text, "generated.rmdp"));
  Figure best{0, 1e300};
  for (int r = 0; r < repetitions; ++r) {
    const auto task = rmdp::domain::compile(domain);
    if (task.statistics.seconds < best.seconds)
      best = {task.statistics.states, task.statistics.seconds};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmdp compile benchmark: states compiled per second at ~1e4 and ~1e5 states"};
  int small = 100, large = 317, repetitions = 3;
  app.add_option("--small", small, "grid width of the small domain (width^2 states)");
  app.add_option("--large", large, "grid width of the large domain");
  app.add_option("--repetitions", repetitions, "compilations per size; the fastest counts")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const Figure a = measure(small, repetitions);
    std::printf("small: %zu states in %.3f s: %.0f states/s (%.2f us/state)\n", a.states, a.seconds,
                static_cast<double>(a.states) / a.seconds,
                1e6 * a.seconds / static_cast<double>(a.states));
    const Figure b = measure(large, repetitions);
    std::printf("large: %zu states in %.3f s: %.0f states/s (%.2f us/state)\n", b.states, b.seconds,
                static_cast<double>(b.states) / b.seconds,
                1e6 * b.seconds / static_cast<double>(b.states));
    const double growth =
        (b.seconds / static_cast<double>(b.states)) / (a.seconds / static_cast<double>(a.states));
    std::printf("cost per state, large/small: %.2f (target <= 1.5)\n", growth);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
