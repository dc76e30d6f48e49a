// Algorithm 3 (active abstraction): the learner acts on the abstract level only, through grounding.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "agents_fixture.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/active_abstraction.hpp"

using namespace rmdp;
using rmdp::test::exact_parameters;

TEST_CASE("active abstraction acts only through grounding and counts its cases", "[active]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.0);
  abstraction::AbstractionSettings cells_only;
  cells_only.abstracted_types = std::vector<std::string>{"cell"};  // at(X); the moves stay ground
  const abstraction::Abstraction a(model, {}, cells_only);
  REQUIRE(a.num_abstract_states() <= 2);
  model::TabularEnvironment env(model, 11);
  abstraction::AbstractEnvironment<model::TabularEnvironment> abstract_env(a, env, 12);
  abstract_env.reset(11);
  agents::ActiveAbstraction learner(a, exact_parameters().sarsa);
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
