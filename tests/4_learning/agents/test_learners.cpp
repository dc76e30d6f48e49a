// Algorithms 2-4 against identities: passive abstraction over the identity abstraction learns
// exactly the concrete Q; S2L-RL following pi_c alone is Sarsa(lambda) bit for bit; grounded
// abstract policies are distributions; past policies are followed and their gaps counted.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/agents/active_abstraction.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/agents/s2l_rl.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

using namespace rmdp;
namespace fs = std::filesystem;

namespace {

abstraction::AbstractionSettings identity_settings() {
  abstraction::AbstractionSettings s;
  s.abstracted_types = std::vector<std::string>{};  // nothing abstracted: one sigma per state
  return s;
}

agents::S2lParameters parameters() {
  agents::S2lParameters p;
  p.sarsa.trace_cutoff = 0.0;  // exact traces: identities hold to the last bit
  return p;
}

void check_distribution(const model::TabularRmdp& model, const eval::PairDistribution& pi) {
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    if (model.is_goal(s)) continue;
    double sum = 0.0;
    for (std::size_t k = 0; k < model.allowed_actions(s).size(); ++k) {
      const double p = pi[model.pair_begin(s) + k];
      CHECK(p >= 0.0);
      sum += p;
    }
    CHECK(sum == Approx(1.0).margin(1e-12));
  }
}

}  // namespace

TEST_CASE("S2L-RL following pi_c alone is Sarsa(lambda), bit for bit", "[s2l][identity]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.1);
  const abstraction::Abstraction abstraction(model);
  const std::uint64_t seed = 42;
  INFO("seed " << seed);
  model::TabularEnvironment env_a(model, seed), env_b(model, seed);
  Rng rng_a(seed + 1), rng_b(seed + 1);
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), parameters().sarsa);
  agents::S2lRl s2l(abstraction, parameters());
  for (int episode = 0; episode < 40; ++episode) {
    const learn::EpisodeRecord a = sarsa.run_episode(env_a, rng_a);
    const agents::EpisodeStatistics b = s2l.run_episode_following(env_b, 0, rng_b);
    REQUIRE(a.steps == b.steps);
    REQUIRE(a.discounted_return == b.discounted_return);
    CHECK(b.policy == agents::PolicyKind::concrete);
  }
  for (std::size_t i = 0; i < sarsa.q().num_entries(); ++i)
    REQUIRE(sarsa.q().data()[i] == s2l.concrete().q().data()[i]);
  CHECK(s2l.selector().count(0) == 0);  // run_episode_following does not touch W
}

TEST_CASE("passive abstraction over the identity abstraction learns exactly the concrete Q",
          "[passive][identity]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.1);
  const abstraction::Abstraction identity(model, {}, identity_settings());
  REQUIRE(identity.num_abstract_states() == model.num_states());
  REQUIRE(identity.num_abstract_actions() == model.num_actions());
  const std::uint64_t seed = 7;
  // Q_0 != 0 as well: then gamma Q(s', .) is not 0 at a goal, so bootstrapping there at either
  // level would part the two tables.
  const double initial_q = GENERATE(0.0, 0.5);
  INFO("seed " << seed << ", Q_0 " << initial_q);
  model::TabularEnvironment env(model, seed);
  Rng rng(seed + 1);
  agents::S2lParameters p = parameters();
  p.sarsa.initial_q = initial_q;
  agents::S2lRl learner(identity, p);
  for (int episode = 0; episode < 30; ++episode) learner.run_episode_following(env, 0, rng);
  const learn::QFunction& q = learner.concrete().q();
  const learn::QFunction& q_ab = learner.abstract_level().q();
  double largest = 0.0;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s)
    for (rmdp::ActionId a : model.allowed_actions(s)) {
      REQUIRE(q_ab(identity.sigma_of(s), identity.alpha_of(s, a)) == q(s, a));
      largest = std::max(largest, std::abs(q(s, a) - initial_q));
    }
  CHECK(largest > 0.0);  // something was learned
}

TEST_CASE(
    "the grounded greedy abstract policy of the identity abstraction is the greedy concrete policy",
    "[evaluation][identity]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.0);
  const abstraction::Abstraction identity(model, {}, identity_settings());
  model::TabularEnvironment env(model, 3);
  Rng rng(4);
  agents::S2lRl learner(identity, parameters());
  for (int episode = 0; episode < 20; ++episode) learner.run_episode_following(env, 0, rng);
  const eval::PairDistribution concrete =
      agents::greedy_distribution(model, learner.concrete().q());
  const eval::PairDistribution grounded =
      agents::grounded_abstract_distribution(identity, learner.abstract_level().q());
  check_distribution(model, grounded);
  for (std::size_t k = 0; k < concrete.size(); ++k)
    CHECK(grounded[k] == Approx(concrete[k]).margin(1e-15));
  CHECK(agents::policy_value(model, grounded) ==
        Approx(agents::policy_value(model, concrete)).margin(1e-12));
}

TEST_CASE(
    "grounded abstract policies of a coarse abstraction are distributions with a value below V*",
    "[evaluation]") {
  const domain::CompiledTask task = domain::compile(
      domain::load_domain(fs::path(RMDP_SOURCE_DIR) / "domains" / "keys_doors.rmdp"));
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  learn::QFunction q_ab(a.num_abstract_states(), a.num_abstract_actions());
  // An arbitrary Q_ab with ties and without.
  for (std::size_t i = 0; i < q_ab.num_entries(); ++i)
    q_ab.data()[i] = static_cast<double>((i * 7) % 3);
  const eval::PairDistribution pi = agents::grounded_abstract_distribution(a, q_ab);
  check_distribution(task.model, pi);
  const double v_star = eval::initial_value(task.model, eval::value_iteration(task.model).values);
  const double v = agents::policy_value(task.model, pi);
  CHECK(v >= 0.0);
  CHECK(v <= v_star + 1e-12);
}

TEST_CASE("active abstraction acts only through grounding and counts its cases", "[active]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.0);
  abstraction::AbstractionSettings cells_only;
  cells_only.abstracted_types = std::vector<std::string>{"cell"};  // at(X); the moves stay ground
  const abstraction::Abstraction a(model, {}, cells_only);
  REQUIRE(a.num_abstract_states() <= 2);
  model::TabularEnvironment env(model, 11);
  abstraction::AbstractEnvironment<model::TabularEnvironment> abstract_env(a, env, 12);
  abstract_env.reset(11);
  agents::ActiveAbstraction learner(a, parameters().sarsa);
  Rng rng(13);
  std::size_t steps = 0;
  for (int episode = 0; episode < 20; ++episode) {
    const agents::EpisodeStatistics e = learner.run_episode(abstract_env, rng);
    CHECK(e.policy == agents::PolicyKind::abstract);
    CHECK(e.groundings + e.grounding_fallbacks == e.steps);
    steps += e.steps;
  }
  CHECK(steps > 0);
  CHECK(abstract_env.statistics().total() == steps);
}

TEST_CASE("S2L-RL follows a past policy greedily and falls back where it knows no sigma",
          "[s2l][past]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.0);
  abstraction::AbstractionSettings cells_only;
  cells_only.abstracted_types = std::vector<std::string>{"cell"};
  const abstraction::Abstraction a(model, {}, cells_only);
  // Past policy 1 knows every sigma and always says the first abstract action; past policy 2 knows
  // none.
  std::vector<std::vector<abstraction::AbstractActionId>> all(a.num_abstract_states()),
      none(a.num_abstract_states());
  for (abstraction::AbstractStateId sigma = 0; sigma < a.num_abstract_states(); ++sigma)
    if (!a.abstract_actions(sigma).empty()) all[sigma] = {a.abstract_actions(sigma)[0]};
  std::vector<agents::PastPolicy> past{agents::PastPolicy("first", all, a.num_abstract_actions()),
                                       agents::PastPolicy("empty", none, a.num_abstract_actions())};
  agents::S2lParameters p = parameters();
  p.sarsa.epsilon = 0.0;  // greedy: every step follows the chosen policy
  agents::S2lRl learner(a, p, past);
  CHECK(learner.num_policies() == 4);
  model::TabularEnvironment env(model, 5);
  env.set_horizon(50);
  Rng rng(6);
  const agents::EpisodeStatistics known = learner.run_episode_following(env, 2, rng);
  CHECK(known.policy == agents::PolicyKind::past);
  CHECK(known.past_index == 0);
  CHECK(known.absent_fallbacks == 0);
  CHECK(known.groundings + known.grounding_fallbacks == known.steps);
  const agents::EpisodeStatistics unknown = learner.run_episode_following(env, 3, rng);
  CHECK(unknown.past_index == 1);
  CHECK(unknown.absent_fallbacks == unknown.steps);
  CHECK(unknown.groundings == 0);
  CHECK_THROWS_AS(learner.run_episode_following(env, 4, rng), std::invalid_argument);
  // A past policy bound to another abstraction is refused.
  std::vector<agents::PastPolicy> wrong{
      agents::PastPolicy("wrong", {{}}, a.num_abstract_actions())};
  if (a.num_abstract_states() != 1)
    CHECK_THROWS_AS(agents::S2lRl(a, p, wrong), std::invalid_argument);
}

TEST_CASE("S2L-RL's greedy concrete policy comes within 2% of V* on keys and doors",
          "[s2l][learning]") {
  const domain::CompiledTask task = domain::compile(
      domain::load_domain(fs::path(RMDP_SOURCE_DIR) / "domains" / "keys_doors.rmdp"));
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  const double v_star = eval::initial_value(task.model, eval::value_iteration(task.model).values);
  const std::uint64_t seed = 2026;
  INFO("seed " << seed << ", V* " << v_star);
  double mean = 0.0;
  const int runs = 5;
  for (int run = 0; run < runs; ++run) {
    model::TabularEnvironment env(task.model, derive_seed(seed, 2 * run));
    Rng rng(derive_seed(seed, 2 * run + 1));
    agents::S2lRl learner(a, agents::S2lParameters{});
    for (int episode = 0; episode < 3000; ++episode) learner.run_episode(env, rng);
    const double v = agents::policy_value(
        task.model, agents::greedy_distribution(task.model, learner.concrete().q()));
    INFO("run " << run << " V(greedy concrete) " << v);
    CHECK(v <= v_star + 1e-9);
    mean += v / runs;
  }
  CHECK(mean >= 0.98 * v_star);
}
