// Learning on the shipped navigation domain: in the first episodes the abstract learners' greedy
// policies are worth more than Sarsa(lambda)'s (the paper's Figure 1), with a margin beyond the
// noise of the runs.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"

using namespace rmdp;
namespace fs = std::filesystem;

namespace {

/// Per run, the mean over the first `first` episodes of the evaluated value of the learner's own
/// policy (concrete for sarsa, abstract otherwise).
std::vector<double> early_values(const abstraction::Abstraction& a, experiment::Algorithm algorithm,
                                 std::size_t first, std::size_t runs, std::uint64_t seed) {
  experiment::ExperimentSettings s;
  s.algorithm = algorithm;
  s.episodes = first;
  s.runs = runs;
  s.seed = seed;
  s.jobs = 2;
  s.eval_every = 1;
  std::vector<double> out;
  for (const experiment::RunResult& run : experiment::run_experiment(a, s).runs) {
    double sum = 0.0;
    for (const agents::EpisodeStatistics& e : run.episodes)
      sum += algorithm == experiment::Algorithm::sarsa ? e.concrete_value : e.abstract_value;
    out.push_back(sum / static_cast<double>(first));
  }
  return out;
}

struct MeanSe {
  double mean = 0.0, se = 0.0;
};

MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  for (double x : v) m.mean += x / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.se = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return m;
}

}  // namespace

TEST_CASE(
    "navigation: active and passive abstraction are worth more than Sarsa(lambda) in the first "
    "episodes",
    "[learning][navigation]") {
  const domain::CompiledTask task = domain::compile(
      domain::load_domain(fs::path(RMDP_SOURCE_DIR) / "domains" / "navigation.rmdp"),
      {{"goal", "81"}});
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  const std::uint64_t seed = 5;
  const std::size_t first = 6, runs = 200;
  const MeanSe sarsa = mean_se(early_values(a, experiment::Algorithm::sarsa, first, runs, seed));
  const MeanSe active = mean_se(early_values(a, experiment::Algorithm::active, first, runs, seed));
  const MeanSe passive =
      mean_se(early_values(a, experiment::Algorithm::passive, first, runs, seed));
  INFO("seed " << seed << "; mean V over the first " << first << " episodes: sarsa " << sarsa.mean
               << " ± " << sarsa.se << ", active " << active.mean << " ± " << active.se
               << ", passive " << passive.mean << " ± " << passive.se);
  // Independent runs: the difference of the means has standard error sqrt(se1^2 + se2^2).
  CHECK(active.mean - sarsa.mean > 3.0 * std::hypot(active.se, sarsa.se));
  CHECK(passive.mean - sarsa.mean > 3.0 * std::hypot(passive.se, sarsa.se));
}
