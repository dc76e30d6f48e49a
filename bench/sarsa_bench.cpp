// Sarsa(lambda) environment steps per second: rmdp::learn::SarsaLambda (ReplacingTraces, cut-off
// 1e-4) against a reference Sarsa(lambda) written here with a plain sparse trace list of distinct
// pairs, swap-and-pop and cut-off 1e-3, the way popular C++ libraries keep their traces (e.g.
// AI-Toolbox's SARSAL::stepUpdateQ).
//
// One invocation measures several models one after the other (--models; sarsa_models.hpp): the
// default 184-cell, 10-move gridworld; the navigation domain compiled from
// domains/navigation.rmdp (goal 4) with its own allowed actions, and with all of its ground actions
// allowed (the others as self-loops); open grids of 10^5 and 10^6 cells. On each, both sides run
// the same environment, the same Algorithm 1 control flow, the same epsilon-greedy draw protocol
// and the same seeds. The reference's epsilon-greedy policy is a plain header-style one written
// below (a fixed yardstick that does not move when the library changes); --reference-policy
// library makes it use rmdp::learn::EpsilonGreedyPolicy instead, so that only the trace handling
// differs. Both choices draw identically (checked at start-up).
//
// Start-up checks (untimed, per model): the reference run with the library's cut-off 1e-4
// reproduces the library's Q bit for bit, and both reference policies draw identically; a failure
// is printed as a WARNING and makes the exit status 1.
//
// Runs are interleaved (library, reference, library, ...); each side reports its median
// steps/second. Timer: the thread's CPU time by default (robust on a shared machine), or
// --clock wall. Each model ends with its ratio library/reference; the last line is the smallest of
// them. See docs/performance.md.
//
// Smoke mode (for a CTest test): rmdp_sarsa_bench --episodes 5 --runs 1 --warmup 0
//   --models gridworld,navigation,navigation-all,grid-1000

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_clock.hpp"
#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/4_learning/learn/epsilon_greedy_policy.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"
#include "rmdp/4_learning/learn/q_matrix.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "sarsa_models.hpp"

namespace {

using rmdp::ActionId;
using rmdp::Rng;
using rmdp::StateId;
using rmdp::learn::EpsilonGreedyPolicy;
using rmdp::learn::QFunction;
using rmdp::learn::SarsaLambda;
using rmdp::learn::SarsaLambdaParameters;
using rmdp::model::TabularEnvironment;
using rmdp::model::TabularRmdp;

constexpr double reference_cutoff = 1e-3;

/// The timer of a run: the thread's CPU time (default; time the thread spends preempted by other
/// processes on a shared machine is not counted) or the wall clock (std::chrono::steady_clock).
bool use_wall_clock = false;

double now_seconds() {
  return rmdp::bench::now_seconds(use_wall_clock);
}

/// What one timed run of `episodes` episodes did.
struct RunResult {
  double seconds = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t last_steps = 0;  // steps of the last min(100, episodes) episodes
  std::uint64_t trace_sum = 0;   // sum over steps of the list length after the update (reference)
  double steps_per_second() const {
    return seconds > 0.0 ? static_cast<double>(steps) / seconds : 0.0;
  }
};

// Run r of both sides uses the same environment and agent seeds.
std::uint64_t env_seed(std::uint64_t master, std::size_t run) {
  return rmdp::derive_seed(master, 2 * run);
}
std::uint64_t agent_seed(std::uint64_t master, std::size_t run) {
  return rmdp::derive_seed(master, 2 * run + 1);
}

template <class Learner, class Episode>
RunResult timed_run(std::size_t episodes, Learner& learner, Episode&& episode) {
  RunResult result;
  const std::size_t tail_from = episodes - std::min<std::size_t>(100, episodes);
  const double start = now_seconds();
  for (std::size_t h = 0; h < episodes; ++h) {
    const std::size_t steps = episode(learner, result);
    result.steps += steps;
    if (h >= tail_from) result.last_steps += steps;
  }
  result.seconds = now_seconds() - start;
  return result;
}

// ---------------------------------------------------------------------------------------------
// Library side: SarsaLambda::run_episode with the default (paper) parameters, trace cut-off 1e-4.

RunResult run_library(const TabularRmdp& model, std::size_t episodes, std::uint64_t master,
                      std::size_t run, QFunction* q_out = nullptr) {
  TabularEnvironment env(model, env_seed(master, run));
  Rng rng(agent_seed(master, run));
  SarsaLambda learner(env.num_states(), env.num_actions());
  const RunResult result = timed_run(
      episodes, learner, [&](SarsaLambda& l, RunResult&) { return l.run_episode(env, rng).steps; });
  if (q_out != nullptr) *q_out = learner.q();
  return result;
}

/// Per-step trace counts of the library, from an untimed replica of run_episode built on
/// SarsaLambda::update: the slots add_to walks (the window, superseded slots included) and the live
/// traces (distinct pairs with eta > 0). The replica must reproduce run_episode's Q exactly.
struct LibraryTraceCounts {
  double slots_per_step = 0.0;
  double live_per_step = 0.0;
  double zero_update_share = 0.0;  // steps whose mu * delta is 0 (no trace walk)
  bool matches_run_episode = false;
};

LibraryTraceCounts count_library_traces(const TabularRmdp& model, std::size_t episodes,
                                        std::uint64_t master) {
  TabularEnvironment env(model, env_seed(master, 0));
  Rng rng(agent_seed(master, 0));
  SarsaLambda learner(env.num_states(), env.num_actions());
  const EpsilonGreedyPolicy behaviour = learner.behaviour_policy();
  const std::size_t window = learner.traces().window();
  std::vector<std::size_t> visits;  // entries visited in this episode, in order
  std::vector<std::uint64_t> seen(learner.q().num_entries(), 0);
  std::uint64_t stamp = 0, steps = 0, slots = 0, live = 0, zero = 0;
  const double mu = learner.parameters().learning_rate;
  auto count_step = [&](double delta) {
    zero += mu * delta == 0.0;
    slots += learner.traces().active_slots();
    ++stamp;
    const std::size_t n = std::min(visits.size(), window);
    for (std::size_t k = visits.size() - n; k < visits.size(); ++k)
      if (seen[visits[k]] != stamp) {
        seen[visits[k]] = stamp;
        ++live;
      }
    ++steps;
  };
  for (std::size_t h = 0; h < episodes; ++h) {
    learner.begin_episode();
    visits.clear();
    StateId s = env.reset();
    const auto allowed = env.allowed_actions(s);
    if (allowed.empty()) continue;
    ActionId a = behaviour.sample(s, allowed, rng);
    for (;;) {
      const auto step = env.step(a);
      const auto next_allowed = env.allowed_actions(step.state);
      visits.push_back(learner.q().index(s, a));
      if (step.terminated || next_allowed.empty()) {
        count_step(learner.update(s, a, step.reward, step.state, 0, true));
        break;
      }
      const ActionId next_action = behaviour.sample(step.state, next_allowed, rng);
      count_step(learner.update(s, a, step.reward, step.state, next_action, false));
      if (step.truncated) break;
      s = step.state;
      a = next_action;
    }
  }
  QFunction q_library(model.num_states(), model.num_actions());
  run_library(model, episodes, master, 0, &q_library);
  LibraryTraceCounts counts;
  counts.slots_per_step = steps ? static_cast<double>(slots) / static_cast<double>(steps) : 0.0;
  counts.live_per_step = steps ? static_cast<double>(live) / static_cast<double>(steps) : 0.0;
  counts.zero_update_share = steps ? static_cast<double>(zero) / static_cast<double>(steps) : 0.0;
  counts.matches_run_episode = rmdp::learn::matrix(q_library) == rmdp::learn::matrix(learner.q());
  return counts;
}

// ---------------------------------------------------------------------------------------------
// Reference side.

/// A plain epsilon-greedy policy with rmdp's draw protocol: one uniform_real; below epsilon one
/// uniform_index over `allowed`; otherwise the argmax over `allowed`, ties broken by one
/// uniform_index over the tied actions in the order of `allowed`.
class PlainEpsilonGreedy {
 public:
  PlainEpsilonGreedy(const QFunction& q, double epsilon) : q_(&q), epsilon_(epsilon) {}

  ActionId sample(StateId s, std::span<const ActionId> allowed, Rng& rng) const {
    if (rmdp::uniform_real(rng) < epsilon_)
      return allowed[rmdp::uniform_index(rng, allowed.size())];
    const double* values = q_->row(s);
    double best = values[allowed[0]];
    ActionId best_action = allowed[0];
    std::size_t ties = 1;
    for (std::size_t i = 1; i < allowed.size(); ++i) {
      const double v = values[allowed[i]];
      if (v > best) {
        best = v;
        best_action = allowed[i];
        ties = 1;
      } else if (v == best) {
        ++ties;
      }
    }
    if (ties == 1) return best_action;
    std::size_t pick = rmdp::uniform_index(rng, ties);
    for (const ActionId a : allowed)
      if (values[a] == best && pick-- == 0) return a;
    return best_action;
  }

 private:
  const QFunction* q_;
  double epsilon_;
};

struct Trace {
  StateId s;
  ActionId a;
  double e;
};

/// Sarsa(lambda) with a std::vector of (state, action, eligibility), written as AI-Toolbox's
/// SARSAL::stepUpdateQ does it: one pass that replaces the visited pair's trace by 1, decays the
/// others by gamma*lambda, drops those below the cut-off by swap-and-pop, and updates Q.
class ReferenceSarsaLambda {
 public:
  ReferenceSarsaLambda(std::size_t num_states, std::size_t num_actions,
                       const SarsaLambdaParameters& p, double cutoff)
      : q_(num_states, num_actions),
        alpha_(p.learning_rate),
        gamma_(p.discount),
        gamma_lambda_(p.discount * p.trace_decay),
        epsilon_(p.epsilon),
        cutoff_(cutoff) {}

  const QFunction& q() const { return q_; }

  /// One episode of Algorithm 1 in `env`, the control flow of SarsaLambda::run_episode.
  template <class Behaviour>
  std::size_t run_episode(TabularEnvironment& env, Rng& rng, std::uint64_t& trace_sum) {
    traces_.clear();
    const Behaviour behaviour(q_, epsilon_);
    std::size_t steps = 0;
    StateId s = env.reset();
    const std::span<const ActionId> allowed = env.allowed_actions(s);
    if (allowed.empty()) return steps;
    ActionId a = behaviour.sample(s, allowed, rng);
    for (;;) {
      const auto step = env.step(a);
      ++steps;
      const auto next_allowed = env.allowed_actions(step.state);
      if (step.terminated || next_allowed.empty()) {
        update(s, a, step.reward - q_(s, a));
        trace_sum += traces_.size();
        return steps;
      }
      const ActionId next_action = behaviour.sample(step.state, next_allowed, rng);
      update(s, a, step.reward + gamma_ * q_(step.state, next_action) - q_(s, a));
      trace_sum += traces_.size();
      if (step.truncated) return steps;
      s = step.state;
      a = next_action;
    }
  }

 private:
  void update(StateId s, ActionId a, double delta) {
    const double error = alpha_ * delta;
    bool new_trace = true;
    for (std::size_t i = 0; i < traces_.size(); ++i) {
      Trace& t = traces_[i];
      if (t.s == s && t.a == a) {
        t.e = 1.0;  // replacing trace
        new_trace = false;
      } else {
        t.e *= gamma_lambda_;
        if (t.e < cutoff_) {
          t = traces_.back();  // swap-and-pop; slot i is visited again
          traces_.pop_back();
          --i;
          continue;
        }
      }
      q_(t.s, t.a) += error * t.e;
    }
    if (new_trace) {
      traces_.push_back({s, a, 1.0});
      q_(s, a) += error;
    }
  }

  QFunction q_;
  std::vector<Trace> traces_;
  double alpha_, gamma_, gamma_lambda_, epsilon_, cutoff_;
};

enum class ReferencePolicy { plain, library };

RunResult run_reference(const TabularRmdp& model, std::size_t episodes, std::uint64_t master,
                        std::size_t run, ReferencePolicy policy, QFunction* q_out = nullptr,
                        double cutoff = reference_cutoff) {
  TabularEnvironment env(model, env_seed(master, run));
  Rng rng(agent_seed(master, run));
  ReferenceSarsaLambda learner(env.num_states(), env.num_actions(), SarsaLambdaParameters{},
                               cutoff);
  const RunResult result =
      policy == ReferencePolicy::plain
          ? timed_run(episodes, learner,
                      [&](ReferenceSarsaLambda& l, RunResult& r) {
                        return l.run_episode<PlainEpsilonGreedy>(env, rng, r.trace_sum);
                      })
          : timed_run(episodes, learner, [&](ReferenceSarsaLambda& l, RunResult& r) {
              return l.run_episode<EpsilonGreedyPolicy>(env, rng, r.trace_sum);
            });
  if (q_out != nullptr) *q_out = learner.q();
  return result;
}

/// Start-up checks of the reference (untimed, run 0). With the library's cut-off it computes the
/// same traces (powers of gamma*lambda by repeated multiplication), the same TD errors and the same
/// single addition per Q entry and step, hence exactly the library's Q; and its two policies draw
/// identically.
struct ReferenceChecks {
  bool matches_library = false;
  bool policies_agree = false;
};

ReferenceChecks check_reference(const TabularRmdp& model, std::size_t episodes,
                                std::uint64_t master) {
  const std::size_t S = model.num_states(), A = model.num_actions();
  QFunction library(S, A), same_cutoff(S, A), plain(S, A), library_policy(S, A);
  run_library(model, episodes, master, 0, &library);
  run_reference(model, episodes, master, 0, ReferencePolicy::plain, &same_cutoff,
                SarsaLambdaParameters{}.trace_cutoff);
  run_reference(model, episodes, master, 0, ReferencePolicy::plain, &plain);
  run_reference(model, episodes, master, 0, ReferencePolicy::library, &library_policy);
  return {rmdp::learn::matrix(same_cutoff) == rmdp::learn::matrix(library),
          rmdp::learn::matrix(plain) == rmdp::learn::matrix(library_policy)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double sum_of(const std::vector<RunResult>& runs, std::uint64_t RunResult::*field) {
  double total = 0.0;
  for (const RunResult& r : runs) total += static_cast<double>(r.*field);
  return total;
}

/// What one model's measurement gave.
struct ModelResult {
  std::string name;
  double library_rate = 0.0, reference_rate = 0.0;
  bool checks_pass = false;
  double ratio() const { return reference_rate > 0.0 ? library_rate / reference_rate : 0.0; }
};

struct Settings {
  std::size_t runs = 21;
  std::size_t episodes = 1000;
  std::size_t warmup = 1;
  std::uint64_t seed = 1;
  ReferencePolicy policy = ReferencePolicy::plain;
  bool verbose = false;
};

ModelResult measure(const rmdp::bench::SarsaModel& m, const Settings& settings) {
  const TabularRmdp& model = m.model;
  const SarsaLambdaParameters p;
  const std::size_t runs = settings.runs, episodes = settings.episodes;
  const std::uint64_t seed = settings.seed;
  std::printf("\n[%s] %s: %zu states, %zu actions, %.2f allowed per state, horizon %zu\n",
              m.name.c_str(), m.description.c_str(), model.num_states(), model.num_actions(),
              static_cast<double>(model.num_pairs()) / static_cast<double>(model.num_states()),
              model.horizon());
  std::fflush(stdout);

  // Untimed: the library's trace counts and the two consistency checks; then warm-up runs.
  const LibraryTraceCounts counts = count_library_traces(model, episodes, seed);
  const ReferenceChecks checks = check_reference(model, episodes, seed);
  for (std::size_t w = 0; w < settings.warmup; ++w) {
    run_library(model, episodes, seed, runs + w);
    run_reference(model, episodes, seed, runs + w, settings.policy);
  }

  std::vector<RunResult> library, reference;
  std::vector<double> library_rate, reference_rate;
  for (std::size_t r = 0; r < runs; ++r) {  // interleaved: A B A B ...
    library.push_back(run_library(model, episodes, seed, r));
    reference.push_back(run_reference(model, episodes, seed, r, settings.policy));
    library_rate.push_back(library.back().steps_per_second());
    reference_rate.push_back(reference.back().steps_per_second());
    if (settings.verbose)
      std::printf(
          "run %2zu: library %7.3f Msteps/s (%7llu steps) | reference %7.3f Msteps/s (%7llu "
          "steps)\n",
          r + 1, library_rate.back() * 1e-6, static_cast<unsigned long long>(library.back().steps),
          reference_rate.back() * 1e-6, static_cast<unsigned long long>(reference.back().steps));
  }

  if (!counts.matches_run_episode)
    std::printf("WARNING: the counting replica of run_episode does not reproduce its Q\n");
  if (!checks.matches_library)
    std::printf("WARNING: the reference with cut-off %.0e does not reproduce the library's Q\n",
                p.trace_cutoff);
  if (!checks.policies_agree)
    std::printf("WARNING: the plain and library reference policies do not agree\n");
  const double tail = static_cast<double>(runs * std::min<std::size_t>(100, episodes));
  const double all = static_cast<double>(runs * episodes);
  ModelResult result{m.name, median(library_rate), median(reference_rate),
                     counts.matches_run_episode && checks.matches_library && checks.policies_agree};
  std::printf(
      "library   (SarsaLambda::run_episode, cut-off %.0e): median %7.3f Msteps/s; %.1f "
      "steps/episode (last 100: %.1f); per step %.1f trace slots, %.1f live traces; %.0f%% of "
      "steps with mu*delta = 0\n",
      p.trace_cutoff, result.library_rate * 1e-6, sum_of(library, &RunResult::steps) / all,
      sum_of(library, &RunResult::last_steps) / tail, counts.slots_per_step, counts.live_per_step,
      100.0 * counts.zero_update_share);
  std::printf(
      "reference (swap-and-pop list, cut-off %.0e):       median %7.3f Msteps/s; %.1f "
      "steps/episode (last 100: %.1f); per step %.1f traces\n",
      reference_cutoff, result.reference_rate * 1e-6, sum_of(reference, &RunResult::steps) / all,
      sum_of(reference, &RunResult::last_steps) / tail,
      sum_of(reference, &RunResult::trace_sum) / sum_of(reference, &RunResult::steps));
  std::printf("[%s] ratio library/reference: %.2f%s\n", m.name.c_str(), result.ratio(),
              result.checks_pass ? "" : " (start-up checks FAILED)");
  std::fflush(stdout);
  return result;
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = list.find(',', from);
    out.push_back(list.substr(from, comma - from));
    if (comma == std::string::npos) return out;
    from = comma + 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Sarsa(lambda) steps per second: rmdp::learn::SarsaLambda vs a swap-and-pop trace list"};
  Settings settings;
  std::string clock = "cpu";
  std::string reference_policy = "plain";
  std::string models = "gridworld,navigation,navigation-all,grid-1e5,grid-1e6";
  std::string navigation = RMDP_SOURCE_DIR "/domains/navigation.rmdp";
  std::string goal = "4";
  app.add_option("--runs", settings.runs,
                 "timed runs per side, interleaved; the median is reported")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  app.add_option("--episodes", settings.episodes, "episodes per run")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000000}));
  app.add_option("--warmup", settings.warmup, "untimed warm-up runs per side");
  app.add_option("--seed", settings.seed,
                 "master seed (run r: environment derive_seed(seed, 2r), agent 2r+1)");
  app.add_option("--clock", clock, "timer: cpu (thread CPU time) or wall (steady_clock)")
      ->check(CLI::IsMember({"cpu", "wall"}));
  app.add_option("--reference-policy", reference_policy,
                 "epsilon-greedy of the reference: plain (written in the bench) or library "
                 "(rmdp::learn::EpsilonGreedyPolicy)")
      ->check(CLI::IsMember({"plain", "library"}));
  app.add_option("--models", models,
                 "comma-separated models, measured one after the other: gridworld, navigation, "
                 "navigation-all (every action allowed), grid-N (an open grid of N cells)");
  app.add_option("--navigation", navigation, "the navigation domain file");
  app.add_option("--goal", goal, "the navigation task's goal cell");
  app.add_flag("--verbose", settings.verbose, "print every run");
  CLI11_PARSE(app, argc, argv);
  use_wall_clock = clock == "wall";
  settings.policy = reference_policy == "plain" ? ReferencePolicy::plain : ReferencePolicy::library;

  try {
    const SarsaLambdaParameters p;
    std::printf(
        "Sarsa(lambda): epsilon %.2f, mu %.2f, gamma %.2f, lambda %.2f; %zu episodes x %zu runs, "
        "seed %llu, %s clock, reference policy %s\n",
        p.epsilon, p.learning_rate, p.discount, p.trace_decay, settings.episodes, settings.runs,
        static_cast<unsigned long long>(settings.seed), use_wall_clock ? "wall" : "thread CPU",
        reference_policy.c_str());
    std::vector<ModelResult> results;
    for (const std::string& name : split(models)) {
      // One model in memory at a time (a grid of 10^6 cells holds several hundred MB).
      const rmdp::bench::SarsaModel m = rmdp::bench::make_sarsa_model(name, navigation, goal);
      results.push_back(measure(m, settings));
    }
    std::printf("\n%-16s %12s %12s %7s\n", "model", "library", "reference", "ratio");
    bool ok = true;
    const ModelResult* smallest = &results.front();
    for (const ModelResult& r : results) {
      std::printf("%-16s %12.3f %12.3f %7.2f%s\n", r.name.c_str(), r.library_rate * 1e-6,
                  r.reference_rate * 1e-6, r.ratio(), r.checks_pass ? "" : "  checks FAILED");
      ok = ok && r.checks_pass;
      if (r.ratio() < smallest->ratio()) smallest = &r;
    }
    std::printf("ratio library/reference: %.2f (smallest, %s)\n", smallest->ratio(),
                smallest->name.c_str());
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rmdp_sarsa_bench: %s\n", e.what());
    return 1;
  }
}
