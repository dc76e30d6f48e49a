// Abstractions of compiled domain tasks: the corridor of the domain tests and the shipped domains.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "support/domain_text.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;
namespace fs = std::filesystem;

namespace {

domain::CompiledTask compile_text(const std::string& text,
                                  const domain::TaskAssignment& task = {}) {
  return domain::compile(domain::check(dsl::parse_text(text, "corridor.rmdp")), task);
}

domain::CompiledTask compile_shipped(const std::string& name,
                                     const domain::TaskAssignment& task = {}) {
  return domain::compile(
      domain::check(dsl::parse_file(fs::path(RMDP_SOURCE_DIR) / "domains" / name)), task);
}

AbstractionSettings with(Semantics semantics, Substitution substitution) {
  AbstractionSettings s;
  s.semantics = semantics;
  s.substitution = substitution;
  return s;
}

}  // namespace

TEST_CASE("the corridor task: at(X) and at(X) ∧ nearGoal", "[domain]") {
  const domain::CompiledTask task = compile_text(test::corridor_domain());
  const Abstraction abs = abstract_task(task);
  REQUIRE(abs.num_abstract_states() == 2);
  CHECK(abs.state_name(0) == "at(X)");
  CHECK(abs.state_name(1) == "at(X) ∧ nearGoal");
  CHECK(abs.members(0).size() == 3);
  CHECK(abs.num_abstract_actions() == 2);
  CHECK(abs.action_name(0) == "left");
  CHECK(abs.action_name(1) == "right");
  for (const Substitution sub : {Substitution::plain, Substitution::injective})
    CHECK(verify_partition(abstract_task(task, with(Semantics::variant, sub))).is_partition());
  // Another task of the domain has the same abstract states under the same names.
  const domain::CompiledTask other = compile_text(test::corridor_domain(), {{"goal", "3"}});
  const Abstraction abs3 = abstract_task(other);
  REQUIRE(abs3.num_abstract_states() == 2);
  CHECK(abs3.state_name(0) == abs.state_name(0));
  CHECK(abs3.state_name(1) == abs.state_name(1));
}

TEST_CASE("the corridor task: Sarsa(lambda) over (sigma, alpha) learns to go right",
          "[domain][sarsa]") {
  const domain::CompiledTask task = compile_text(test::corridor_domain());
  const Abstraction abs = abstract_task(task);
  model::TabularEnvironment concrete(task.model);
  AbstractEnvironment env(abs, concrete);
  env.reset(17);
  learn::SarsaLambda sarsa(env.num_states(), env.num_actions());
  Rng rng(17);
  std::size_t goals = 0;
  for (int e = 0; e < 300; ++e) goals += sarsa.run_episode(env, rng).goal_reached;
  CHECK(goals > 250);
  const AbstractActionId right = *abs.find_action("right"), left = *abs.find_action("left");
  const AbstractStateId far = *abs.find_state("at(X)");
  CHECK(sarsa.q()(far, right) > sarsa.q()(far, left));
  CHECK(env.statistics().fallbacks > 0);  // `left` chosen in at(1), where only `right` is allowed
}

TEST_CASE("the observed predicates of the task are the description", "[domain]") {
  const domain::CompiledTask task =
      compile_text(test::corridor_with("discount 0.9;", "observe at;\ndiscount 0.9;"));
  const Abstraction abs = abstract_task(task);
  REQUIRE(abs.num_abstract_states() == 1);
  CHECK(abs.state_name(0) == "at(X)");
  CHECK(verify_partition(abs).is_partition());
  // Leaving out the only observed predicate leaves the empty description.
  AbstractionSettings s;
  s.left_out_predicates = {"at"};
  CHECK(abstract_task(task, s).state_name(0) == "⊤");
}

TEST_CASE("the shipped domains: abstraction and partition verification", "[domain][shipped]") {
  for (const std::string name : {"blocksworld.rmdp", "keys_doors.rmdp"}) {
    const domain::CompiledTask task = compile_shipped(name);
    INFO(name);
    const Abstraction variant =
        abstract_task(task, with(Semantics::variant, Substitution::injective));
    CHECK(variant.num_abstract_states() > 1);
    CHECK(variant.num_abstract_states() <= variant.num_states());
    const PartitionReport r = verify_partition(variant);
    INFO(describe(r, variant));
    CHECK(r.is_partition());
    const Abstraction core = abstract_task(task, with(Semantics::core, Substitution::plain));
    CHECK(core.num_abstract_states() <= variant.num_abstract_states());
    CHECK(verify_partition(core).is_partition());
    const Abstraction plain = abstract_task(task, with(Semantics::variant, Substitution::plain));
    const PartitionReport p = verify_partition(plain);
    CHECK(p.covers());
    CHECK(p.agrees_with_map() == true);
    CHECK(p.is_partition() == p.counterexample.empty());
  }
}

TEST_CASE(
    "explore_by: navigation abstract states explore the abstract actions of their region kind",
    "[domain][explore]") {
  const domain::CompiledTask task = compile_shipped("navigation.rmdp", {{"goal", "4"}});
  const Abstraction members_only = abstract_task(task);
  AbstractionSettings by_region;
  by_region.explore_by = {"inRoom", "inCorridor"};
  const Abstraction grouped = abstract_task(task, by_region);
  REQUIRE(grouped.num_abstract_states() == members_only.num_abstract_states());
  const auto names = [&](const Abstraction& a, AbstractStateId sigma) {
    std::set<std::string> out;
    for (const AbstractActionId alpha : a.abstract_actions(sigma)) out.insert(a.action_name(alpha));
    return out;
  };
  std::set<std::set<std::string>> room_sets, corridor_sets;
  for (AbstractStateId sigma = 0; sigma < grouped.num_abstract_states(); ++sigma) {
    const std::string& name = grouped.state_name(sigma);
    INFO(name);
    const std::set<std::string> explored = names(grouped, sigma), own = names(members_only, sigma);
    // Grouping only adds actions: what the members allow is still explored.
    CHECK(std::includes(explored.begin(), explored.end(), own.begin(), own.end()));
    if (name.find("inRoom(") != std::string::npos) {
      room_sets.insert(explored);
      for (const std::string& a : explored) CHECK(a.find("Marker") == std::string::npos);
    } else if (name.find("inCorridor(") != std::string::npos) {
      corridor_sets.insert(explored);
      for (const std::string& a : explored) CHECK(a.find("Empty") == std::string::npos);
    }
  }
  // One action set per region kind.
  CHECK(room_sets.size() == 1);
  CHECK(corridor_sets.size() == 1);
  CHECK(grouped.mean_abstract_actions() > members_only.mean_abstract_actions());
  // Grounding an explored alpha that s cannot instantiate falls back to A^s.
  Rng rng(3);
  std::size_t fallbacks = 0;
  for (rmdp::StateId s = 0; s < task.model.num_states(); ++s) {
    if (task.model.is_goal(s)) continue;
    for (const AbstractActionId alpha : grouped.abstract_actions(grouped.sigma_of(s)))
      fallbacks += grouped.grounding(alpha, s, rng).fallback();
  }
  CHECK(fallbacks > 0);
}

TEST_CASE("explore_by names state predicates of the description", "[domain][explore]") {
  const domain::CompiledTask task = compile_shipped("navigation.rmdp", {{"goal", "4"}});
  AbstractionSettings bad;
  bad.explore_by = {"inKitchen"};
  CHECK_THROWS_WITH(abstract_task(task, bad),
                    Catch::Contains("inKitchen") && Catch::Contains("explore-by"));
  bad.explore_by = {"goToEmptyAppGoal"};
  CHECK_THROWS_AS(abstract_task(task, bad), SettingsError);
}

namespace {

// The paper's action sets on the navigation domain (Section 5.1): every action predicate less
// markers in rooms and empty space in corridors.
AbstractionSettings papers_eight() {
  AbstractionSettings s;
  s.explore_all = true;
  s.explore_except = {{"inRoom", "goToMarkerAppGoal"},
                      {"inRoom", "goToMarkerAwayGoal"},
                      {"inCorridor", "goToEmptyAppGoal"},
                      {"inCorridor", "goToEmptyAwayGoal"}};
  return s;
}

}  // namespace

TEST_CASE("explore_all with the paper's exclusions: 8 abstract actions per navigation sigma",
          "[domain][explore]") {
  for (const char* goal : {"4", "12", "81", "95", "181"}) {
    INFO("goal " << goal);
    const domain::CompiledTask task = compile_shipped("navigation.rmdp", {{"goal", goal}});
    const Abstraction abs = abstract_task(task, papers_eight());
    REQUIRE(abs.num_abstract_actions() == 10);
    std::size_t non_goal = 0;
    for (AbstractStateId sigma = 0; sigma < abs.num_abstract_states(); ++sigma) {
      const std::string& name = abs.state_name(sigma);
      INFO(name);
      const auto members = abs.members(sigma);
      if (std::all_of(members.begin(), members.end(),
                      [&](rmdp::StateId s) { return task.model.is_goal(s); })) {
        CHECK(abs.abstract_actions(sigma).empty());
        continue;
      }
      ++non_goal;
      CHECK(abs.abstract_actions(sigma).size() == 8);
      const bool room = name.find("inRoom(") != std::string::npos;
      CHECK(room != (name.find("inCorridor(") != std::string::npos));  // exactly one region kind
      for (const AbstractActionId alpha : abs.abstract_actions(sigma)) {
        const std::string& action = abs.action_name(alpha);
        CHECK(action.find(room ? "Marker" : "Empty") == std::string::npos);
      }
    }
    CHECK(non_goal + 1 >= abs.num_abstract_states());
    CHECK(abs.mean_abstract_actions() > 7.0);
  }
}

TEST_CASE("explore_except alone leaves the navigation abstraction as it is", "[domain][explore]") {
  // Rooms show no markers and corridors no empty space, so the exclusions rule out nothing a
  // member can instantiate.
  const domain::CompiledTask task = compile_shipped("navigation.rmdp", {{"goal", "4"}});
  AbstractionSettings except = papers_eight();
  except.explore_all = false;
  const Abstraction plain = abstract_task(task), excepted = abstract_task(task, except);
  REQUIRE(excepted.num_abstract_states() == plain.num_abstract_states());
  for (AbstractStateId sigma = 0; sigma < plain.num_abstract_states(); ++sigma) {
    CHECK(excepted.state_name(sigma) == plain.state_name(sigma));
    const auto a = plain.abstract_actions(sigma), b = excepted.abstract_actions(sigma);
    CHECK(std::vector<AbstractActionId>(a.begin(), a.end()) ==
          std::vector<AbstractActionId>(b.begin(), b.end()));
  }
  CHECK(excepted.mean_abstract_actions() == plain.mean_abstract_actions());
}

TEST_CASE("explore_except and explore_all errors on the navigation domain", "[domain][explore]") {
  const domain::CompiledTask task = compile_shipped("navigation.rmdp", {{"goal", "4"}});
  AbstractionSettings bad = papers_eight();
  bad.explore_except.push_back({"inKitchen", "goToEmptyAppGoal"});
  CHECK_THROWS_WITH(
      abstract_task(task, bad),
      Catch::Contains("AbstractionSettings::explore_except") && Catch::Contains("inKitchen"));
  bad = papers_eight();
  bad.explore_except.push_back({"inRoom", "goToKitchen"});
  CHECK_THROWS_WITH(abstract_task(task, bad),
                    Catch::Contains("AbstractionSettings::explore_except") &&
                        Catch::Contains("unknown action 'goToKitchen'"));
  bad = papers_eight();
  bad.explore_by = {"inRoom", "inCorridor"};
  CHECK_THROWS_WITH(abstract_task(task, bad), Catch::Contains("AbstractionSettings::explore_by"));
}
