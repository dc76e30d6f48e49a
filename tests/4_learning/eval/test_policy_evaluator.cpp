#include "rmdp/4_learning/eval/policy_evaluator.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "support/small_models.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using test::max_difference;

namespace {

/// n states with both actions of ChainVocabulary allowed in every state but the last two (a goal
/// with R = 1 and a terminal state with R = -1), each action reaching `fanout` random states with
/// random probabilities and transition rewards in [-1, 1].
model::TabularRmdp random_model(std::size_t n, std::size_t fanout, double gamma,
                                std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<StateId> state(0, static_cast<StateId>(n - 1));
  test::ChainVocabulary v(n);
  model::TabularRmdpBuilder b(v.states, v.actions);
  for (std::size_t i = 0; i < n; ++i)
    b.add_state(v.state(i), i + 2 == n ? 1.0 : (i + 1 == n ? -1.0 : 0.0), i + 2 == n, i + 1 == n);
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("stay"), {}}));
  for (StateId s = 0; s + 2 < n; ++s)
    for (ActionId a = 0; a < 2; ++a) {
      std::vector<double> weight(fanout);
      for (double& w : weight) w = 0.05 + unit(rng);
      double total = 0.0;
      for (const double w : weight) total += w;
      std::vector<StateId> next;
      while (next.size() < fanout) {
        const StateId candidate = state(rng);
        if (std::find(next.begin(), next.end(), candidate) == next.end()) next.push_back(candidate);
      }
      for (std::size_t j = 0; j < fanout; ++j)
        b.add_transition(s, a, next[j], weight[j] / total, 2 * unit(rng) - 1);
    }
  std::vector<double> b0(n, 0.0);
  b0[0] = 1.0;
  b.set_initial(b0);
  b.set_discount(gamma);
  return b.build();
}

/// A random policy over the model's pairs; with `deterministic`, one action per state.
eval::PairDistribution random_policy(const model::TabularRmdp& model, bool deterministic,
                                     std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  eval::PairDistribution pi(model.num_pairs(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    const std::size_t k = model.allowed_actions(s).size();
    if (model.is_terminal(s) || k == 0) continue;
    double* out = pi.data() + model.pair_begin(s);
    if (deterministic) {
      out[std::uniform_int_distribution<std::size_t>(0, k - 1)(rng)] = 1.0;
      continue;
    }
    double total = 0.0;
    for (std::size_t j = 0; j < k; ++j) total += out[j] = unit(rng);
    for (std::size_t j = 0; j < k; ++j) out[j] /= total;
  }
  return pi;
}

eval::PairDistribution uniform_policy(const model::TabularRmdp& model) {
  eval::PairDistribution pi(model.num_pairs(), 0.0);
  for (StateId s = 0; s < model.num_states(); ++s) {
    const std::size_t k = model.allowed_actions(s).size();
    if (model.is_terminal(s)) continue;
    for (std::size_t j = 0; j < k; ++j) pi[model.pair_begin(s) + j] = 1.0 / static_cast<double>(k);
  }
  return pi;
}

/// An open width x width grid (goal in a corner), compass moves with a slip.
model::TabularRmdp open_grid(std::size_t width, double slip, double gamma) {
  gridworld::GridworldSpec spec;
  for (std::size_t y = 0; y < width; ++y) {
    spec.map += std::string(width, '.');
    if (y == 0) spec.map.back() = 'G';
    spec.map += '\n';
  }
  spec.moves = gridworld::compass_moves();
  spec.slip = slip;
  spec.discount = gamma;
  return gridworld::make_gridworld(spec);
}

double sup_norm(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

eval::EvaluationSettings with_method(eval::EvaluationMethod method) {
  eval::EvaluationSettings settings;
  settings.method = method;
  return settings;
}

}  // namespace

TEST_CASE("the iterative solver agrees with the LU within its stated bound", "[evaluator]") {
  std::mt19937 rng(7);
  for (const double gamma : {0.5, 0.9, 0.99}) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const model::TabularRmdp model = random_model(300, 1 + seed % 4, gamma, seed);
      const eval::PairDistribution pi = random_policy(model, seed % 2 == 0, rng);
      const std::vector<double> exact =
          eval::evaluate_policy(model, pi, with_method(eval::EvaluationMethod::sparse_lu));
      eval::PolicyEvaluator iterative(with_method(eval::EvaluationMethod::iterative));
      const std::vector<double> v = iterative.evaluate(model, pi);
      const eval::EvaluationReport& report = iterative.last_report();
      INFO("gamma " << gamma << " seed " << seed);
      REQUIRE(report.method == eval::EvaluationMethod::iterative);
      CHECK(report.error_bound <= 1e-9 * sup_norm(v));
      // The LU's own rounding is far below the bound's 1e-9 (about 1e-15 of V's scale).
      CHECK(max_difference(v, exact) <= report.error_bound + 1e-13 * sup_norm(exact));
      // The bound is the residual over 1 - q, with 1 - q <= 1.
      CHECK(eval::bellman_residual(model, pi, v) <= report.error_bound + 1e-15 * sup_norm(v));
    }
  }
}

TEST_CASE("the iterative solver matches value iteration on a slippery grid", "[evaluator]") {
  const model::TabularRmdp grid = open_grid(50, 0.2, 0.95);
  const eval::PairDistribution pi = uniform_policy(grid);
  REQUIRE(eval::choose_method(grid, pi) == eval::EvaluationMethod::iterative);
  eval::PolicyEvaluator evaluator;
  const std::vector<double> v = evaluator.evaluate(grid, pi);
  REQUIRE(evaluator.last_report().method == eval::EvaluationMethod::iterative);
  const std::vector<double> reference = eval::evaluate_policy_iteratively(grid, pi, 1e-15);
  CHECK(max_difference(v, reference) <= 1e-9 * sup_norm(reference));
  const std::vector<double> exact =
      eval::evaluate_policy(grid, pi, with_method(eval::EvaluationMethod::sparse_lu));
  CHECK(max_difference(v, exact) <= evaluator.last_report().error_bound + 1e-15);
  CHECK(sup_norm(exact) > 0.5);  // the goal's neighbours: the bound is relative to a real scale
}

TEST_CASE("the method follows the size and the contraction", "[evaluator]") {
  const model::TabularRmdp small = test::make_chain(10, 0.7, 0.9);
  const std::vector<ActionId> zeros(10, 0);
  const eval::PairDistribution right = eval::deterministic_distribution(small, zeros);
  CHECK(eval::choose_method(small, right) == eval::EvaluationMethod::sparse_lu);

  eval::EvaluationSettings low;
  low.direct_limit = 9;
  CHECK(eval::choose_method(small, right, low) == eval::EvaluationMethod::iterative);
  low.direct_limit = 10;
  CHECK(eval::choose_method(small, right, low) == eval::EvaluationMethod::sparse_lu);
  CHECK(eval::choose_method(small, right, with_method(eval::EvaluationMethod::iterative)) ==
        eval::EvaluationMethod::iterative);

  // gamma = 0.99999: the bound r / (1 - q) would need a residual near the rounding of V itself,
  // so the LU solves it even when the iterative method is asked for.
  const model::TabularRmdp slow = test::make_chain(10, 0.7, 0.99999);
  CHECK(eval::choose_method(slow, right, with_method(eval::EvaluationMethod::iterative)) ==
        eval::EvaluationMethod::sparse_lu);
  eval::PolicyEvaluator evaluator(with_method(eval::EvaluationMethod::iterative));
  const std::vector<double> v = evaluator.evaluate(slow, right);
  CHECK(evaluator.last_report().method == eval::EvaluationMethod::sparse_lu);
  CHECK(v == eval::evaluate_policy(slow, right, with_method(eval::EvaluationMethod::sparse_lu)));
  // Room for the bound at gamma = 0.999.
  const model::TabularRmdp fast = test::make_chain(10, 0.7, 0.999);
  CHECK(eval::choose_method(fast, right, with_method(eval::EvaluationMethod::iterative)) ==
        eval::EvaluationMethod::iterative);

  const model::TabularRmdp grid = open_grid(50, 0.1, 0.95);
  CHECK(eval::choose_method(grid, uniform_policy(grid)) == eval::EvaluationMethod::iterative);
  CHECK(eval::choose_method(grid, uniform_policy(grid),
                            with_method(eval::EvaluationMethod::sparse_lu)) ==
        eval::EvaluationMethod::sparse_lu);
}

TEST_CASE("an iterative solve that cannot meet its bound falls back to the LU", "[evaluator]") {
  const model::TabularRmdp model = random_model(200, 3, 0.9, 11);
  std::mt19937 rng(3);
  const eval::PairDistribution pi = random_policy(model, false, rng);
  eval::EvaluationSettings none = with_method(eval::EvaluationMethod::iterative);
  none.max_iterations = 0;
  eval::PolicyEvaluator evaluator(none);
  const std::vector<double> v = evaluator.evaluate(model, pi);
  CHECK(evaluator.last_report().method == eval::EvaluationMethod::sparse_lu);
  CHECK(v == eval::evaluate_policy(model, pi, with_method(eval::EvaluationMethod::sparse_lu)));
}

TEST_CASE("a reused LU analysis gives the fresh solve's numbers bit for bit", "[evaluator]") {
  const model::TabularRmdp model = random_model(150, 3, 0.95, 5);
  std::mt19937 rng(9);
  // Two supports (deterministic policies) and, for each, stochastic policies sharing the support
  // of "both actions": patterns repeat with new values, and whole systems repeat.
  const eval::PairDistribution first = random_policy(model, true, rng);
  const eval::PairDistribution second = random_policy(model, true, rng);
  std::vector<eval::PairDistribution> policies{first, second, first};
  for (int i = 0; i < 3; ++i) policies.push_back(random_policy(model, false, rng));
  policies.push_back(second);
  policies.push_back(policies[5]);

  const auto lu = with_method(eval::EvaluationMethod::sparse_lu);
  eval::PolicyEvaluator evaluator(lu);
  std::vector<bool> reused, answered;
  for (const eval::PairDistribution& pi : policies) {
    const std::vector<double> v = evaluator.evaluate(model, pi);
    CHECK(v == eval::evaluate_policy(model, pi, lu));  // == on doubles: bit for bit
    reused.push_back(evaluator.last_report().pattern_reused);
    answered.push_back(evaluator.last_report().answer_reused);
  }
  CHECK(reused == std::vector<bool>{false, false, true, false, true, true, true, true});
  CHECK(answered == std::vector<bool>{false, false, true, false, false, false, true, true});

  // One slot: two alternating patterns evict each other and are analysed afresh every time.
  eval::EvaluationSettings one = lu;
  one.cached_patterns = 1;
  eval::PolicyEvaluator small(one);
  for (const eval::PairDistribution* pi : {&first, &second, &first}) {
    CHECK(small.evaluate(model, *pi) == eval::evaluate_policy(model, *pi, lu));
    CHECK_FALSE(small.last_report().pattern_reused);
  }
}

TEST_CASE("one evaluator serves several models", "[evaluator]") {
  // The same pattern in two models with different values: the cache is keyed by the system.
  const model::TabularRmdp a = test::make_chain(8, 0.7, 0.9);
  const model::TabularRmdp b = test::make_chain(8, 0.6, 0.9);
  const std::vector<ActionId> zeros(8, 0);
  const eval::PairDistribution right = eval::deterministic_distribution(a, zeros);
  eval::PolicyEvaluator evaluator;
  const std::vector<double> va = evaluator.evaluate(a, right);
  const std::vector<double> vb = evaluator.evaluate(b, right);
  CHECK(evaluator.last_report().pattern_reused);
  CHECK_FALSE(evaluator.last_report().answer_reused);
  CHECK(va == eval::evaluate_policy(a, right));
  CHECK(vb == eval::evaluate_policy(b, right));
  CHECK(va != vb);
}

TEST_CASE("evaluator settings and policies are checked", "[evaluator]") {
  eval::EvaluationSettings bad;
  bad.tolerance = 0.0;
  try {
    eval::PolicyEvaluator{bad};
    FAIL("a tolerance of 0 was accepted");
  } catch (const SettingsError& e) {
    CHECK(e.setting() == "EvaluationSettings::tolerance");
    CHECK(
        std::string(e.what()).starts_with("EvaluationSettings::tolerance must be positive, got 0"));
  }
  const model::TabularRmdp chain = test::make_chain(4, 0.5, 0.9);
  eval::PolicyEvaluator evaluator;
  CHECK_THROWS_AS(evaluator.evaluate(chain, eval::PairDistribution(chain.num_pairs(), 0.0)), Error);
}

TEST_CASE("an evaluator bound to a model answers a repeated policy from memory", "[evaluator]") {
  const model::TabularRmdp model = random_model(120, 2, 0.9, 21);
  std::mt19937 rng(4);
  const eval::PairDistribution a = random_policy(model, true, rng);
  const eval::PairDistribution b = random_policy(model, false, rng);
  eval::PolicyEvaluator bound(model);
  REQUIRE(bound.model() == &model);
  std::vector<bool> answered;
  for (const eval::PairDistribution* pi : {&a, &b, &a, &b, &b}) {
    CHECK(bound.evaluate(*pi) == eval::evaluate_policy(model, *pi));
    answered.push_back(bound.last_report().answer_reused);
  }
  CHECK(answered == std::vector<bool>{false, false, true, true, true});
  eval::PolicyEvaluator unbound;
  CHECK_THROWS_AS(unbound.evaluate(a), std::logic_error);
}
