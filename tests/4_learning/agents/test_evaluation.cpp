// The exact values of learned policies: grounded abstract policies are distributions, and over
// the identity abstraction the grounded greedy abstract policy is the greedy concrete one.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "agents_fixture.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/agents/s2l_rl.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"

using namespace rmdp;
using rmdp::test::exact_parameters;
using rmdp::test::identity_settings;
namespace fs = std::filesystem;

namespace {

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

TEST_CASE(
    "the grounded greedy abstract policy of the identity abstraction is the greedy concrete policy",
    "[evaluation][identity]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.0);
  const abstraction::Abstraction identity(model, {}, identity_settings());
  model::TabularEnvironment env(model, 3);
  Rng rng(4);
  agents::S2lRl learner(identity, exact_parameters());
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

TEST_CASE("a grounded policy whose abstract actions share one ground action gives it at most 1",
          "[evaluation]") {
  // Navigation with only rooms abstracted and the actions explored by inRoom and inCorridor: in
  // some states several tied abstract actions ground to the same single action, whose shares
  // 1/k add up to a hair above 1 in floating point.
  const domain::CompiledTask task = domain::compile(
      domain::load_domain(fs::path(RMDP_SOURCE_DIR) / "domains" / "navigation.rmdp"),
      {{"goal", "4"}});
  abstraction::AbstractionSettings settings;
  settings.abstracted_types = std::vector<std::string>{"room"};
  settings.explore_by = {"inRoom", "inCorridor"};
  const abstraction::Abstraction a = abstraction::abstract_task(task, settings);
  for (const double tie : {0.0, 1.0}) {
    learn::QFunction q_ab(a.num_abstract_states(), a.num_abstract_actions(), tie);
    const eval::PairDistribution pi = agents::grounded_abstract_distribution(a, q_ab);
    for (const double p : pi) CHECK(p <= 1.0);
    check_distribution(task.model, pi);
    CHECK(std::isfinite(agents::policy_value(task.model, pi)));
  }
}
