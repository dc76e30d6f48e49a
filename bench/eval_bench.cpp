// Exact policy evaluation: today's plain SparseLU (EvaluationMethod::sparse_lu, one fresh
// factorisation per solve) against the method PolicyEvaluator chooses (automatic), and the
// library's value-iteration evaluator, on open grids of W x W cells (4 moves, slip 0.1), on the
// generated logistics domain (bench/generated_logistics.hpp, compiled through rmdp::domain) and,
// for the reuse of the LU's symbolic analysis, on the 184-cell benchmark gridworld solved again
// and again with policies of one support. Sides interleaved per repetition; CPU time of this
// thread. Pin it: taskset -c 1 rmdp_eval_bench (docs/performance.md, "Exact policy evaluation").

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "generated_logistics.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"

namespace {

using namespace rmdp;

model::TabularRmdp open_grid(std::size_t width) {
  gridworld::GridworldSpec spec;
  spec.map.reserve(width * (width + 1));
  for (std::size_t y = 0; y < width; ++y) {
    spec.map.append(width, '.');
    if (y == 0) spec.map.back() = 'G';
    spec.map += '\n';
  }
  spec.moves = gridworld::compass_moves();
  spec.slip = 0.1;
  return gridworld::make_gridworld(spec);
}

/// pi(a | s) uniform over A^s, or with `tilt` > 0 the first action weighted 1 + tilt (the same
/// support, other values).
eval::PairDistribution uniform_policy(const model::TabularRmdp& model, double tilt = 0.0) {
  eval::PairDistribution pi(model.num_pairs(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    const std::size_t k = model.allowed_actions(s).size();
    if (model.is_terminal(s) || k == 0) continue;
    const double total = static_cast<double>(k) + tilt;
    for (std::size_t j = 0; j < k; ++j)
      pi[model.pair_begin(s) + j] = (j == 0 ? 1.0 + tilt : 1.0) / total;
  }
  return pi;
}

double sup_norm(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

struct Options {
  std::vector<std::size_t> grids{100, 316, 1000};
  bench::LogisticsSize logistics;
  bool no_logistics = false;
  int repetitions = 3;
  std::size_t lu_limit = 2000000;
  std::size_t vi_limit = 2000000;
  int reuse_solves = 2000;
  bool wall = false;
  eval::EvaluationSettings chosen;
};

// Best-of-`repetitions` seconds of each side, interleaved: LU, chosen, value iteration, LU, ...
void compare(const std::string& name, const model::TabularRmdp& model, const Options& o) {
  const eval::PairDistribution pi = uniform_policy(model);
  eval::EvaluationSettings lu_settings;
  lu_settings.method = eval::EvaluationMethod::sparse_lu;
  const bool with_lu = model.num_states() <= o.lu_limit;
  const bool with_vi = model.num_states() <= o.vi_limit;
  double best_lu = 1e300, best_chosen = 1e300, best_vi = 1e300;
  std::vector<double> lu, chosen, vi;
  eval::EvaluationReport report;
  for (int r = 0; r < o.repetitions; ++r) {
    double t = bench::now_seconds(o.wall);
    if (with_lu) {
      lu = eval::evaluate_policy(model, pi, lu_settings);
      best_lu = std::min(best_lu, bench::now_seconds(o.wall) - t);
    }
    t = bench::now_seconds(o.wall);
    eval::PolicyEvaluator evaluator(o.chosen);  // fresh: nothing cached from the last repetition
    chosen = evaluator.evaluate(model, pi);
    best_chosen = std::min(best_chosen, bench::now_seconds(o.wall) - t);
    report = evaluator.last_report();
    if (with_vi) {
      t = bench::now_seconds(o.wall);
      vi = eval::evaluate_policy_iteratively(model, pi);
      best_vi = std::min(best_vi, bench::now_seconds(o.wall) - t);
    }
  }
  const char* method = report.method == eval::EvaluationMethod::iterative ? "iterative" : "LU";
  std::printf("%-22s %9zu states  chosen (%s, %zu iterations, bound %.2e of |V|) %.4f s",
              name.c_str(), model.num_states(), method, report.iterations,
              report.error_bound / std::max(sup_norm(chosen), 1e-300), best_chosen);
  if (with_lu)
    std::printf("  LU %.4f s  ratio LU/chosen %.2f  |chosen - LU| %.1e of |V|", best_lu,
                best_lu / best_chosen, max_difference(chosen, lu) / std::max(sup_norm(lu), 1e-300));
  if (with_vi)
    std::printf("  VI(1e-13) %.4f s  ratio VI/chosen %.2f", best_vi, best_vi / best_chosen);
  std::printf("\n");
}

// The same support solved `solves` times with alternating values: a fresh LU each time against
// one evaluator that keeps the symbolic analysis (answers checked bit for bit).
void compare_reuse(const Options& o) {
  const model::TabularRmdp model = gridworld::make_default_gridworld();
  const std::vector<eval::PairDistribution> policies{uniform_policy(model, 0.0),
                                                     uniform_policy(model, 0.5)};
  eval::EvaluationSettings lu_settings;
  lu_settings.method = eval::EvaluationMethod::sparse_lu;
  eval::PolicyEvaluator evaluator(lu_settings);
  // Two evaluations that reuse the analysis but never the answer: the systems alternate with a
  // third that has the same pattern.
  const eval::PairDistribution third = uniform_policy(model, 0.25);
  double fresh = 0.0, reused = 0.0;
  bool identical = true;
  std::size_t reuses = 0;
  for (int i = 0; i < o.reuse_solves; ++i) {
    const eval::PairDistribution& pi = i % 2 ? policies[i % 4 == 1 ? 0 : 1] : third;
    double t = bench::now_seconds(o.wall);
    const std::vector<double> a = eval::evaluate_policy(model, pi, lu_settings);
    fresh += bench::now_seconds(o.wall) - t;
    t = bench::now_seconds(o.wall);
    const std::vector<double> b = evaluator.evaluate(model, pi);
    reused += bench::now_seconds(o.wall) - t;
    identical = identical && a == b;
    reuses += evaluator.last_report().pattern_reused && !evaluator.last_report().answer_reused;
  }
  const double n = static_cast<double>(o.reuse_solves);
  std::printf(
      "%-22s %9zu states  fresh LU %.1f us/solve  reused analysis %.1f us/solve  ratio "
      "%.2f  (%zu of %d solves reused the analysis, answers %s)\n",
      "gridworld 184, reuse", model.num_states(), 1e6 * fresh / n, 1e6 * reused / n, fresh / reused,
      reuses, o.reuse_solves, identical ? "bit-identical" : "DIFFERENT");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmdp evaluation benchmark: plain SparseLU against the chosen method"};
  Options o;
  app.add_option("--grid", o.grids, "widths W of the W x W open grids");
  app.add_option("--trucks", o.logistics.trucks, "logistics: trucks");
  app.add_option("--packages", o.logistics.packages, "logistics: packages");
  app.add_option("--cities", o.logistics.cities, "logistics: cities");
  app.add_option("--locations-per-city", o.logistics.locations_per_city,
                 "logistics: locations per city");
  app.add_flag("--no-logistics", o.no_logistics, "skip the logistics domain");
  app.add_option("--repetitions", o.repetitions, "repetitions per side (best of)");
  app.add_option("--lu-limit", o.lu_limit, "skip the plain LU above this many states");
  app.add_option("--vi-limit", o.vi_limit, "skip value iteration above this many states");
  app.add_option("--reuse-solves", o.reuse_solves, "solves of the analysis-reuse comparison");
  app.add_option("--direct-limit", o.chosen.direct_limit,
                 "the chosen side's EvaluationSettings::direct_limit (0: iterative at every size)");
  app.add_flag("--wall", o.wall, "wall-clock time instead of this thread's CPU time");
  bool print_logistics = false;
  app.add_flag("--print-logistics", print_logistics,
               "print the logistics domain's text (for rmdp learn) and exit");
  CLI11_PARSE(app, argc, argv);
  if (print_logistics) {
    std::fputs(bench::generated_logistics(o.logistics).c_str(), stdout);
    return 0;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it is measured

  compare_reuse(o);
  for (const std::size_t w : o.grids)
    compare("grid " + std::to_string(w) + "x" + std::to_string(w), open_grid(w), o);
  if (!o.no_logistics) {
    const double t = bench::now_seconds(true);
    const domain::CompiledTask task = domain::compile(
        domain::check(dsl::parse_text(bench::generated_logistics(o.logistics), "logistics.rmdp")));
    std::printf("logistics: %zu states, %zu transitions, compiled in %.1f s\n",
                task.model.num_states(), task.model.num_transitions(),
                bench::now_seconds(true) - t);
    compare("logistics", task.model, o);
  }
  return 0;
}
