// Compilation speed of conditional and universal effects: the cost per state of a generated
// domain whose `carry` action moves every box on the robot's cell with `forall` and `when`,
// against the same dynamics written as plain listed outcomes (each box's move chosen by the
// precondition, a box that stays deleted and added again: the add wins). Both give the same model
// (checked here: same states and transitions). Target: effects / plain <= 1.5.
//
// The domain: a W x W grid, the robot moves alone (`move`) or with the boxes on its cell
// (`carry`, which succeeds with probability 0.8); K boxes; b0 the robot in a corner, the boxes
// along the first row. At most W^(2(K+1)) reachable states (boxes carried together stay together).

#include <cstdio>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace {

std::string cell(int x, int y) {
  return "c" + std::to_string(x) + "_" + std::to_string(y);
}

std::string generated_domain(int width, int boxes, bool with_effects) {
  std::ostringstream o;
  o << "domain carry;\ntype cell;\ntype box;\nconstants {\n";
  for (int x = 0; x < width; ++x)
    for (int y = 0; y < width; ++y) o << "  " << cell(x, y) << " : cell;\n";
  for (int b = 1; b <= boxes; ++b) o << "  b" << b << " : box;\n";
  o << "}\nfluent at(cell), on(box, cell);\nstatic next(cell, cell);\nfacts {\n";
  for (int x = 0; x < width; ++x)
    for (int y = 0; y < width; ++y) {
      if (x + 1 < width)
        o << "  next(" << cell(x, y) << ", " << cell(x + 1, y) << "); next(" << cell(x + 1, y)
          << ", " << cell(x, y) << ");\n";
      if (y + 1 < width)
        o << "  next(" << cell(x, y) << ", " << cell(x, y + 1) << "); next(" << cell(x, y + 1)
          << ", " << cell(x, y) << ");\n";
    }
  o << "}\naction move(X : cell, Y : cell) {\n  pre {| at(X), next(X, Y) |}\n"
       "  outcome 1 { del at(X); add at(Y); }\n}\n";
  if (with_effects) {
    o << "action carry(X : cell, Y : cell) {\n  pre {| at(X), next(X, Y) |}\n"
         "  outcome 0.8 {\n    del at(X); add at(Y);\n"
         "    forall (B : box) { when {| on(B, X) |} { del on(B, X); add on(B, Y); } }\n  }\n"
         "  outcome 0.2 { }\n}\n";
  } else {
    o << "action carry(X : cell, Y : cell) {\n  pre {| at(X), next(X, Y)";
    for (int b = 1; b <= boxes; ++b)
      o << ",\n    (on(b" << b << ", X) -> F" << b << " = X, T" << b << " = Y ; on(b" << b << ", F"
        << b << "), T" << b << " = F" << b << ")";
    o << " |}\n  outcome 0.8 {\n    del at(X); add at(Y);\n";
    for (int b = 1; b <= boxes; ++b)
      o << "    del on(b" << b << ", F" << b << "); add on(b" << b << ", T" << b << ");\n";
    o << "  }\n  outcome 0.2 { }\n}\n";
  }
  o << "reward -1 on move;\nreward -1 on carry;\ngoal {| at(" << cell(width - 1, width - 1) << ")";
  for (int b = 1; b <= boxes; ++b) o << ", on(b" << b << ", " << cell(width - 1, width - 1) << ")";
  o << " |};\ninitial { 1: at(" << cell(0, 0) << ")";
  for (int b = 1; b <= boxes; ++b) o << ", on(b" << b << ", " << cell((b - 1) % width, 0) << ")";
  o << "; }\ndiscount 0.95;\n";
  return o.str();
}

struct Figure {
  std::size_t states = 0;
  std::size_t transitions = 0;
  double seconds = 1e300;  // the fastest compilation, CPU time of the calling thread
};

Figure measure(int width, int boxes, bool with_effects, int repetitions) {
  const rmdp::domain::Domain domain = rmdp::domain::check(
      rmdp::dsl::parse_text(generated_domain(width, boxes, with_effects), "carry.rmdp"));
  Figure best;
  for (int r = 0; r < repetitions; ++r) {
    const double start = rmdp::bench::now_seconds(false);
    const auto task = rmdp::domain::compile(domain);
    const double seconds = rmdp::bench::now_seconds(false) - start;
    if (seconds < best.seconds)
      best = {task.statistics.states, task.statistics.transitions, seconds};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rmdp effects compile benchmark: forall/when effects against plain listed outcomes, per "
      "state"};
  int width = 5, boxes = 2, repetitions = 3;
  bool print = false;
  app.add_option("--width", width, "grid width (width^2 cells)")->check(CLI::PositiveNumber);
  app.add_option("--boxes", boxes, "number of boxes")->check(CLI::PositiveNumber);
  app.add_option("--repetitions", repetitions, "compilations per version; the fastest counts")
      ->check(CLI::PositiveNumber);
  app.add_flag("--print", print, "print the two generated domains and exit");
  CLI11_PARSE(app, argc, argv);
  if (print) {
    std::printf("%s\n// ----\n%s", generated_domain(width, boxes, true).c_str(),
                generated_domain(width, boxes, false).c_str());
    return 0;
  }
  try {
    const Figure plain = measure(width, boxes, false, repetitions);
    const Figure effects = measure(width, boxes, true, repetitions);
    if (plain.states != effects.states || plain.transitions != effects.transitions) {
      std::fprintf(stderr, "the two versions differ: %zu/%zu states, %zu/%zu transitions\n",
                   plain.states, effects.states, plain.transitions, effects.transitions);
      return 1;
    }
    const auto per_state = [](const Figure& f) {
      return 1e6 * f.seconds / static_cast<double>(f.states);
    };
    std::printf("plain listed outcomes: %zu states, %zu transitions in %.3f s (%.2f us/state)\n",
                plain.states, plain.transitions, plain.seconds, per_state(plain));
    std::printf("forall/when effects:   %zu states, %zu transitions in %.3f s (%.2f us/state)\n",
                effects.states, effects.transitions, effects.seconds, per_state(effects));
    std::printf("cost per state, effects/plain: %.2f (target <= 1.5)\n",
                per_state(effects) / per_state(plain));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
