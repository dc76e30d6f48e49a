#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "support/small_models.hpp"

using namespace rmdp;
using rmdp::ActionId;
using rmdp::StateId;

namespace {

// Algorithm 1 written out with full |S| x |A| tables, following the documented draw protocol of
// EpsilonGreedyPolicy / GreedyPolicy, but sharing no code with the library's learner.
struct PlainSarsa {
  std::size_t actions;
  double mu, gamma, lambda, epsilon, cutoff;
  std::vector<double> q, eta;

  PlainSarsa(std::size_t states, std::size_t num_actions, const learn::SarsaLambdaParameters& p)
      : actions(num_actions),
        mu(p.learning_rate),
        gamma(p.discount),
        lambda(p.trace_decay),
        epsilon(p.epsilon),
        cutoff(p.trace_cutoff),
        q(states * num_actions, 0.0),
        eta(q.size(), 0.0) {}

  ActionId choose(StateId s, std::span<const ActionId> allowed, Rng& rng) const {
    if (uniform_real(rng) < epsilon) return allowed[uniform_index(rng, allowed.size())];
    double best = q[s * actions + allowed[0]];
    for (ActionId a : allowed) best = std::max(best, q[s * actions + a]);
    std::vector<ActionId> ties;
    for (ActionId a : allowed)
      if (q[s * actions + a] == best) ties.push_back(a);
    return ties.size() == 1 ? ties[0] : ties[uniform_index(rng, ties.size())];
  }

  void episode(model::TabularEnvironment& env, Rng& rng) {
    std::fill(eta.begin(), eta.end(), 0.0);
    const double decay = gamma * lambda;
    StateId s = env.reset();
    ActionId a = choose(s, env.allowed_actions(s), rng);
    for (;;) {
      const model::StepResult r = env.step(a);
      const bool terminal = r.terminated;
      ActionId next = 0;
      if (!terminal) next = choose(r.state, env.allowed_actions(r.state), rng);
      const double delta =
          r.reward + (terminal ? 0.0 : gamma * q[r.state * actions + next]) - q[s * actions + a];
      for (double& e : eta) {
        e *= decay;
        if (e < cutoff) e = 0.0;
      }
      eta[s * actions + a] = 1.0;
      for (std::size_t i = 0; i < q.size(); ++i) q[i] += mu * delta * eta[i];
      if (terminal || r.truncated) return;
      s = r.state;
      a = next;
    }
  }
};

double max_difference(const learn::SarsaLambda& library, const PlainSarsa& plain) {
  const auto& q = library.q();
  double worst = 0.0;
  for (StateId s = 0; s < q.num_states(); ++s)
    for (ActionId a = 0; a < q.num_actions(); ++a)
      worst = std::max(worst, std::abs(q(s, a) - plain.q[s * q.num_actions() + a]));
  return worst;
}

void compare_with_plain(double cutoff, std::uint64_t seed) {
  INFO("seed " << seed << ", cut-off " << cutoff);
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.2);
  learn::SarsaLambdaParameters p;
  p.trace_cutoff = cutoff;
  learn::SarsaLambda library(model.num_states(), model.num_actions(), p);
  PlainSarsa plain(model.num_states(), model.num_actions(), p);
  model::TabularEnvironment env_a(model, seed), env_b(model, seed);
  Rng rng_a(derive_seed(seed, 1)), rng_b(derive_seed(seed, 1));
  std::size_t steps = 0, goals = 0;
  for (int episode = 0; episode < 120; ++episode) {
    const learn::EpisodeRecord record = library.run_episode(env_a, rng_a);
    plain.episode(env_b, rng_b);
    steps += record.steps;
    goals += record.goal_reached;
    REQUIRE(env_a.state() == env_b.state());  // same trajectory, same stream
  }
  CHECK(goals > 60);  // the run did learn something, so Q is far from trivial
  CHECK(steps > 2000);
  CHECK(max_difference(library, plain) <= 1e-9);
}

}  // namespace

TEST_CASE("exact Sarsa(lambda) equals a full-table Algorithm 1 on the same stream", "[sarsa]") {
  compare_with_plain(0.0, 31337);
}

TEST_CASE("cut-off Sarsa(lambda) equals Algorithm 1 with traces below the cut-off zeroed",
          "[sarsa]") {
  compare_with_plain(1e-4, 4242);
}

TEST_CASE("one update follows the TD error of Algorithm 1", "[sarsa]") {
  learn::SarsaLambdaParameters p;
  p.learning_rate = 0.5;
  p.discount = 0.9;
  p.trace_decay = 0.5;
  p.trace_cutoff = 0.0;
  learn::SarsaLambda sarsa(3, 2, p);
  sarsa.begin_episode();
  sarsa.q()(1, 1) = 2.0;
  // delta = 1 + 0.9 * 2 - 0 = 2.8; Q(0,0) += 0.5 * 2.8.
  CHECK(sarsa.update(0, 0, 1.0, 1, 1, false) == Approx(2.8));
  CHECK(sarsa.q()(0, 0) == Approx(1.4));
  // Terminal: delta = 0 - Q(1,1) = -2; Q(1,1) += 0.5 * -2 * 1; Q(0,0) += 0.5 * -2 * 0.45.
  CHECK(sarsa.update(1, 1, 0.0, 2, 0, true) == Approx(-2.0));
  CHECK(sarsa.q()(1, 1) == Approx(1.0));
  CHECK(sarsa.q()(0, 0) == Approx(1.4 - 0.45));
}

TEST_CASE("parameter setters reject a value out of range as a programming error", "[sarsa]") {
  learn::SarsaLambda sarsa(2, 2);
  CHECK_THROWS_AS(sarsa.set_learning_rate(1.5), std::invalid_argument);
  CHECK_THROWS_AS(sarsa.set_discount(1.0), std::invalid_argument);
  CHECK_THROWS_AS(sarsa.set_trace_decay(-0.1), std::invalid_argument);
  CHECK_THROWS_AS(sarsa.set_epsilon(2.0), std::invalid_argument);
  CHECK_THROWS_AS(sarsa.set_trace_cutoff(1e-3), std::invalid_argument);
  CHECK_THROWS_WITH(sarsa.set_learning_rate(-1.0),
                    "SarsaLambdaParameters::learning_rate must be in [0, 1], got -1");
  sarsa.set_trace_cutoff(0.0);
  CHECK(sarsa.traces().window() == learn::ReplacingTraces::unbounded);
}

TEST_CASE("episode records count steps and discounted return", "[sarsa]") {
  const std::uint64_t seed = 5;
  INFO("seed " << seed);
  const model::TabularRmdp model = gridworld::make_default_gridworld();
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions());
  model::TabularEnvironment env(model, seed);
  Rng rng(seed);
  int goals = 0;
  for (int i = 0; i < 50; ++i) {
    const learn::EpisodeRecord r = sarsa.run_episode(env, rng);
    goals += r.goal_reached;
    CHECK(r.steps >= 1);
    CHECK(r.steps <= model.horizon());
    CHECK(r.goal_reached != r.truncated);
    if (r.goal_reached) {
      CHECK(r.total_reward == 1.0);
      CHECK(r.discounted_return == Approx(std::pow(0.95, static_cast<double>(r.steps - 1))));
    } else {
      CHECK(r.total_reward == 0.0);
      CHECK(r.steps == model.horizon());
    }
  }
  // Both kinds of episode occurred, so the checks of each branch ran.
  INFO(goals << " of 50 episodes reached the goal");
  CHECK(goals > 0);
  CHECK(goals < 50);
}

TEST_CASE("the TD error bootstraps on Q(s', a') at non-terminal steps and not at terminal ones",
          "[sarsa][td]") {
  learn::SarsaLambdaParameters p;
  p.learning_rate = 0.5;
  p.discount = 0.9;
  p.trace_decay = 0.5;
  p.trace_cutoff = 0.0;
  learn::SarsaLambda sarsa(3, 2, p);
  sarsa.begin_episode();
  // Every entry non-zero, so that a missing or spurious gamma Q(s', a') term changes delta.
  sarsa.q()(0, 0) = 0.5;
  sarsa.q()(0, 1) = -1.0;
  sarsa.q()(1, 0) = 7.0;
  sarsa.q()(1, 1) = 2.0;
  sarsa.q()(2, 0) = 3.0;
  sarsa.q()(2, 1) = 4.0;
  // Non-terminal: delta = r + gamma Q(s', a') - Q(s, a) = 1 + 0.9 * 2 - 0.5, with a' = 1 (not
  // the greedy a' = 0 of Q-learning).
  CHECK(sarsa.update(0, 0, 1.0, 1, 1, false) == Approx(2.3));
  CHECK(sarsa.q()(0, 0) == Approx(0.5 + 0.5 * 2.3));
  // Terminal: delta = r - Q(s, a) = 0.5 - 2, whatever a' and Q(s', .) are.
  CHECK(sarsa.update(1, 1, 0.5, 2, 1, true) == Approx(-1.5));
  CHECK(sarsa.q()(1, 1) == Approx(2.0 - 0.5 * 1.5));
  CHECK(sarsa.q()(0, 0) == Approx(0.5 + 0.5 * 2.3 - 0.5 * 1.5 * 0.45));  // eta(0, 0) = gamma lambda
  // The untouched entries, the terminal state's among them, keep their values.
  CHECK(sarsa.q()(0, 1) == -1.0);
  CHECK(sarsa.q()(1, 0) == 7.0);
  CHECK(sarsa.q()(2, 0) == 3.0);
  CHECK(sarsa.q()(2, 1) == 4.0);
  // Terminal with a' = 0, as run_episode passes it: still no bootstrap on Q(s', 0) = 3.
  sarsa.begin_episode();
  CHECK(sarsa.update(0, 1, 0.0, 2, 0, true) == Approx(1.0));
  CHECK(sarsa.q()(0, 1) == Approx(-0.5));
}

TEST_CASE("run_episode drops the bootstrap term at a goal and keeps it at truncation",
          "[sarsa][td]") {
  // Chain s0 -> s1 -> s2 (goal, R = 1) with deterministic `right`; Q_0 = 0.5 everywhere, so that
  // gamma Q(s', a') is never 0. Greedy (epsilon = 0) with all ties: a0 is drawn uniformly.
  const double gamma = 0.9;
  const model::TabularRmdp model = test::make_chain(3, 1.0, gamma);
  learn::SarsaLambdaParameters p;
  p.learning_rate = 0.5;
  p.discount = gamma;
  p.trace_decay = 0.0;  // one entry moves per step: each delta can be read off Q
  p.trace_cutoff = 0.0;
  p.epsilon = 0.0;
  p.initial_q = 0.5;
  const std::uint64_t seed = 17;
  INFO("seed " << seed);
  model::TabularEnvironment env(model, seed);
  Rng rng(seed);

  // Horizon 1 from s0: s1 is not terminal, delta = 0 + gamma 0.5 - 0.5 whichever a0 and a1 are.
  env.set_horizon(1);
  {
    learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), p);
    const learn::EpisodeRecord r = sarsa.run_episode(env, rng);
    REQUIRE(r.truncated);
    const double moved = 0.5 + 0.5 * (gamma * 0.5 - 0.5);
    const bool right = sarsa.q()(0, 0) != 0.5;
    CHECK(sarsa.q()(0, right ? 0 : 1) == Approx(moved));
    CHECK(sarsa.q()(0, right ? 1 : 0) == 0.5);
  }
  // `right` from s1 enters the goal: delta = 1 - Q(s1, right), without the goal's Q_0 = 0.5.
  // (s1, right) is visited once per episode, on its last step, so its value before the episode is
  // its value before that step.
  env.set_horizon(1000);
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), p);
  for (int episode = 0; episode < 3; ++episode) {
    const double before = sarsa.q()(1, 0);
    const learn::EpisodeRecord r = sarsa.run_episode(env, rng);
    REQUIRE(r.goal_reached);
    CHECK(sarsa.q()(1, 0) == Approx(before + 0.5 * (1.0 - before)));
    CHECK(sarsa.q()(2, 0) == 0.5);  // the goal's entries are never updated
    CHECK(sarsa.q()(2, 1) == 0.5);
  }
}

TEST_CASE("parameters out of range are settings errors naming the field", "[sarsa]") {
  const auto problem_of = [](const learn::SarsaLambdaParameters& p) -> std::string {
    try {
      learn::validate(p);
    } catch (const rmdp::SettingsError& e) {
      // The constructor refuses the same setting.
      CHECK_THROWS_AS(learn::SarsaLambda(2, 2, p), rmdp::SettingsError);
      CHECK_THROWS_WITH(learn::SarsaLambda(2, 2, p), std::string(e.what()));
      return e.what();
    }
    return "accepted";
  };
  learn::SarsaLambdaParameters p;
  CHECK(problem_of(p) == "accepted");
  p.learning_rate = 1.5;
  CHECK(problem_of(p) == "SarsaLambdaParameters::learning_rate must be in [0, 1], got 1.5");
  p = {};
  p.epsilon = -0.5;
  CHECK(problem_of(p) == "SarsaLambdaParameters::epsilon must be in [0, 1], got -0.5");
  p = {};
  p.discount = 1.0;
  CHECK(problem_of(p) == "SarsaLambdaParameters::discount must be in [0, 1), got 1");
  p = {};
  p.trace_decay = 2.0;
  CHECK(problem_of(p) == "SarsaLambdaParameters::trace_decay must be in [0, 1], got 2");
  p = {};
  p.trace_cutoff = 1e-3;
  CHECK(problem_of(p) == "SarsaLambdaParameters::trace_cutoff must be in [0, 1e-4], got 0.001");
  p = {};
  p.initial_q = std::numeric_limits<double>::infinity();
  CHECK(problem_of(p) == "SarsaLambdaParameters::initial_q must be finite, got inf");
  // The first field out of range, in declaration order.
  p.learning_rate = 2.0;
  CHECK(problem_of(p) == "SarsaLambdaParameters::learning_rate must be in [0, 1], got 2");
}

TEST_CASE("run_episode ends at a terminal state without bootstrapping or reaching the goal",
          "[sarsa][td][terminal]") {
  // The cliff walk with p = 0: `right` always falls into the terminal s3 (R = -1). Q_0 = 0.5, so
  // a bootstrap on Q(s3, .) would show; greedy ties between right and stay are drawn uniformly,
  // and horizon 1 ends an episode that stays.
  const double gamma = 0.9;
  const model::TabularRmdp model = test::make_cliff(0.0, gamma);
  learn::SarsaLambdaParameters p;
  p.learning_rate = 0.5;
  p.discount = gamma;
  p.trace_decay = 0.0;
  p.trace_cutoff = 0.0;
  p.epsilon = 0.0;
  p.initial_q = 0.5;
  const std::uint64_t seed = 3;
  INFO("seed " << seed);
  model::TabularEnvironment env(model, seed);
  env.set_horizon(1);
  Rng rng(seed);
  int fell = 0;
  for (int i = 0; i < 40; ++i) {
    learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), p);
    const learn::EpisodeRecord r = sarsa.run_episode(env, rng);
    if (r.truncated) continue;  // stayed
    ++fell;
    CHECK_FALSE(r.goal_reached);
    CHECK(r.steps == 1);
    CHECK(r.total_reward == -1.0);
    // delta = r - Q(s0, right) = -1 - 0.5, no gamma Q(s3, a') term.
    CHECK(sarsa.q()(0, 0) == Approx(0.5 + 0.5 * (-1.5)));
  }
  INFO(fell << " of 40 episodes fell");
  CHECK(fell > 0);
}

TEST_CASE("a step with mu * delta = 0 changes Q as the full update does, signs of zero included",
          "[sarsa][td]") {
  // The full update adds mu * delta * eta = +0.0 to every traced entry; that changes no value but
  // turns a -0.0 into +0.0. Q_0 = +0.0 (no entry is ever -0.0) and Q_0 = -0.0 (every entry is).
  for (const double q0 : {0.0, -0.0}) {
    INFO("Q_0 = " << q0 << (std::signbit(q0) ? " (-0.0)" : ""));
    learn::SarsaLambdaParameters p;
    p.initial_q = q0;
    learn::SarsaLambda sarsa(3, 2, p);
    sarsa.begin_episode();
    // delta = 0 + gamma Q(1, 0) - Q(0, 0) = 0 (+0.0 for either Q_0), twice.
    CHECK(sarsa.update(0, 0, 0.0, 1, 0, false) == 0.0);
    CHECK(sarsa.update(1, 0, 0.0, 2, 0, false) == 0.0);
    CHECK_FALSE(std::signbit(sarsa.q()(0, 0)));  // traced: -0.0 + +0.0 = +0.0
    CHECK_FALSE(std::signbit(sarsa.q()(1, 0)));
    CHECK(std::signbit(sarsa.q()(0, 1)) == std::signbit(q0));  // never traced: Q_0
    CHECK(std::signbit(sarsa.q()(2, 0)) == std::signbit(q0));
    // A non-zero step after zero ones sees the same traces as with the full update.
    CHECK(sarsa.update(2, 1, 1.0, 0, 1, true) == 1.0);
    CHECK(sarsa.q()(2, 1) == 0.05);
    CHECK(sarsa.q()(1, 0) == 0.05 * 0.95 * 0.9);
    CHECK(sarsa.q()(0, 0) == 0.05 * (0.95 * 0.9 * (0.95 * 0.9)));
  }
}
