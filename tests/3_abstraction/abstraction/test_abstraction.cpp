#include <catch2/catch.hpp>

#include <map>

#include "models.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;
using Catch::Matchers::Contains;

namespace {

std::vector<std::string> sigma_names(const Abstraction& abs) {
  std::vector<std::string> out;
  for (AbstractStateId s = 0; s < abs.num_abstract_states(); ++s) out.push_back(abs.state_name(s));
  return out;
}

std::vector<std::string> action_names(const Abstraction& abs,
                                      std::span<const AbstractActionId> alphas) {
  std::vector<std::string> out;
  for (const auto a : alphas) out.push_back(abs.action_name(a));
  return out;
}

}  // namespace

TEST_CASE("the abstraction map of the navigation task", "[abstraction]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model);
  CHECK(abs.num_states() == 11);
  CHECK(abs.num_actions() == 7);
  CHECK(abs.num_abstract_states() == 9);  // 2 ~ 3 and 1 ~ 9
  CHECK(abs.num_abstract_actions() == 3);
  // Ids follow the natural order of the names (find_state is a binary search over them).
  for (AbstractStateId s = 0; s < abs.num_abstract_states(); ++s) {
    CHECK(abs.find_state(abs.state_name(s)) == s);
    for (const auto member : abs.members(s)) CHECK(abs.sigma_of(member) == s);
  }
  CHECK_FALSE(abs.find_state("inRoom(X) ∧ flies"));
  std::size_t total = 0;
  for (AbstractStateId s = 0; s < abs.num_abstract_states(); ++s) total += abs.members(s).size();
  CHECK(total == abs.num_states());
  // A_ab and A_alpha.
  CHECK(action_names(abs, std::vector<AbstractActionId>{0, 1, 2}) ==
        std::vector<std::string>{"goToDoorAppGoal(X)", "goToDoorAwayGoal(X)", "goToEmptyAppGoal"});
  CHECK(abs.ground_actions(0).size() == 3);
  CHECK(abs.ground_actions(2).size() == 1);
  CHECK(abs.find_action("goToDoorAwayGoal(X)") == 1u);
  // A_alpha ∩ A^s and the instantiable abstract actions of a state.
  CHECK(action_names(abs, abs.instantiable_actions(2)) ==
        std::vector<std::string>{"goToDoorAppGoal(X)", "goToDoorAwayGoal(X)"});
  REQUIRE(abs.allowed_ground_actions(10, 1).size() == 3);
  CHECK(abs.allowed_ground_actions(10, 0).empty());
  CHECK(abs.instantiable_actions(4).empty());  // the goal
  // The abstract actions of a sigma are those of its non-goal members: states 1 and 9 differ.
  const AbstractStateId s1 = abs.sigma_of(1);
  CHECK(action_names(abs, abs.abstract_actions(s1)) ==
        std::vector<std::string>{"goToDoorAppGoal(X)", "goToEmptyAppGoal"});
  CHECK(abs.abstract_actions(abs.sigma_of(4)).empty());
  // Also when it shares its room with other sigmas whose actions it would otherwise explore.
  AbstractionSettings by_region;
  by_region.explore_by = {"inRoom", "inCorridor"};
  const Abstraction grouped(nav.model, {}, by_region);
  REQUIRE(grouped.members(grouped.sigma_of(4)).size() == 1);
  CHECK(grouped.abstract_actions(grouped.sigma_of(4)).empty());
  CHECK(!grouped.abstract_actions(grouped.sigma_of(0)).empty());  // inRoom(X) ∧ ... ∧ nearGoal
  CHECK(abs.mean_abstract_actions() > 1.0);
  // The description that was abstracted.
  CHECK(abs.description(0).size() == 4);
  CHECK(abs.statistics().distinct_patterns == 9);  // 2 and 3, 1 and 9 share their raw patterns
}

TEST_CASE("the names and ids of abstract states do not depend on declaration order",
          "[abstraction]") {
  const test::Navigation a(0), b(1);
  const Abstraction x(a.model), y(b.model);
  CHECK(sigma_names(x) == sigma_names(y));
  for (rmdp::StateId s = 0; s < x.num_states(); ++s) CHECK(x.sigma_of(s) == y.sigma_of(s));
  for (rmdp::ActionId act = 0; act < x.num_actions(); ++act)
    CHECK(x.action_name(x.alpha_of(act)) == y.action_name(y.alpha_of(act)));
  // Under core semantics as well.
  AbstractionSettings core;
  core.semantics = Semantics::core;
  CHECK(sigma_names(Abstraction(a.model, {}, core)) == sigma_names(Abstraction(b.model, {}, core)));
}

TEST_CASE("core semantics gives coarser abstract states", "[abstraction][core]") {
  const test::Navigation nav;
  AbstractionSettings settings;
  settings.semantics = Semantics::core;
  const Abstraction abs(nav.model, {}, settings);
  const Abstraction variant(nav.model);
  CHECK(abs.num_abstract_states() < variant.num_abstract_states());
  // seeDoor(Y) ∧ seeDoor(Z) ∧ appGoal(Y) folds onto seeDoor(Y) ∧ appGoal(Y): states 5 and 6 meet.
  CHECK(abs.sigma_of(5) == abs.sigma_of(6));
  CHECK(abs.state_name(abs.sigma_of(5)) == "inCorridor(X) ∧ seeDoor(Y) ∧ appGoal(Y)");
  // One, two or three doors seen from the corridor: one abstract state.
  CHECK(abs.sigma_of(7) == abs.sigma_of(8));
  CHECK(abs.sigma_of(8) == abs.sigma_of(10));
  CHECK(abs.state_name(abs.sigma_of(7)) == "inCorridor(X) ∧ seeDoor(Y)");
  // Two doors with different relations to the goal do not fold.
  CHECK(abs.state_name(abs.sigma_of(2)) ==
        "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ seeDoor(Z) ∧ awayGoal(Z)");
}

TEST_CASE("the amount of abstraction: abstracted types, left-out and unobserved predicates",
          "[abstraction][settings]") {
  const test::Navigation nav;
  const model::Vocabulary& v = *nav.bases.vocabulary;
  AbstractionSettings doors;
  doors.abstracted_types = std::vector<std::string>{"door"};
  const Abstraction d(nav.model, {}, doors);
  CHECK(d.state_name(d.sigma_of(0)) == "seeDoor(X) ∧ appGoal(X) ∧ inRoom(r2) ∧ nearGoal");
  CHECK(d.sigma_of(1) != d.sigma_of(9));  // r1 and r2 stay apart
  AbstractionSettings none;
  none.abstracted_types = std::vector<std::string>{};
  const Abstraction g(nav.model, {}, none);
  CHECK(g.num_abstract_states() == g.num_states());
  CHECK(g.state_name(g.sigma_of(4)) == "inRoom(r2) ∧ nearGoal");
  CHECK(g.action_name(g.alpha_of(0)) == "goToDoorAppGoal(d1)");
  CHECK(g.num_abstract_actions() == g.num_actions());
  // Left out: nearGoal disappears from the description, so states 0 and 1 become one sigma.
  AbstractionSettings left;
  left.left_out_predicates = {"nearGoal"};
  const Abstraction l(nav.model, {}, left);
  CHECK(l.sigma_of(0) == l.sigma_of(1));
  CHECK(l.state_name(l.sigma_of(4)) == "inRoom(X)");
  // The same through the observed mask of a compiled task.
  std::vector<bool> observed(v.num_predicates(), true);
  observed[*v.find_predicate("nearGoal")] = false;
  const Abstraction o(nav.model, observed);
  CHECK(sigma_names(o) == sigma_names(l));
  CHECK(o.description(0).size() == 3);
  // Bad settings name the item.
  AbstractionSettings bad;
  bad.abstracted_types = std::vector<std::string>{"planet"};
  CHECK_THROWS_WITH(Abstraction(nav.model, {}, bad), Contains("unknown type 'planet'"));
  bad.abstracted_types.reset();
  bad.left_out_predicates = {"flies"};
  CHECK_THROWS_WITH(Abstraction(nav.model, {}, bad), Contains("unknown predicate 'flies'"));
}

TEST_CASE("grounding draws uniformly from A_alpha ∩ A^s, else from A^s",
          "[abstraction][grounding]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model);
  const AbstractActionId away = *abs.find_action("goToDoorAwayGoal(X)");
  const AbstractActionId app = *abs.find_action("goToDoorAppGoal(X)");
  Rng rng(11), replay(11);
  std::map<rmdp::ActionId, int> counts;
  const auto candidates = abs.allowed_ground_actions(10, away);
  for (int i = 0; i < 3000; ++i) {
    const Grounding g = abs.grounding(away, 10, rng);
    CHECK(g.kind == GroundingCase::instantiated);
    // The draw protocol: one uniform_index over A_alpha ∩ A^s.
    CHECK(g.action == candidates[uniform_index(replay, candidates.size())]);
    ++counts[g.action];
  }
  REQUIRE(counts.size() == 3);
  for (const auto& [a, c] : counts) {
    CHECK(abs.alpha_of(a) == away);
    CHECK(c == Approx(1000).margin(120));
  }
  // State 9 sees a door but only goToEmptyAppGoal is allowed: the fallback case.
  const Grounding f = abs.grounding(app, 9, rng);
  CHECK(f.fallback());
  CHECK(nav.model.action_name(f.action) == "goToEmptyAppGoal");
  CHECK(uniform_index(replay, 1) == 0);  // the fallback drew once too: streams stay in step
  CHECK(rng() == replay());
  CHECK_THROWS_AS(abs.grounding(app, 4, rng), std::invalid_argument);  // a goal has no action
  CHECK_THROWS_AS(abs.grounding(99, 0, rng), std::invalid_argument);
  CHECK_THROWS_AS(abs.grounding(app, 99, rng), std::invalid_argument);
}

TEST_CASE("explore_all: every non-goal sigma explores A_ab, less its explore_except actions",
          "[abstraction][explore]") {
  const test::Navigation nav;
  const Abstraction members_only(nav.model);
  AbstractionSettings all;
  all.explore_all = true;
  const Abstraction every(nav.model, {}, all);
  REQUIRE(every.num_abstract_actions() == 3);
  REQUIRE(every.num_abstract_states() == members_only.num_abstract_states());
  const std::vector<std::string> a_ab = {"goToDoorAppGoal(X)", "goToDoorAwayGoal(X)",
                                         "goToEmptyAppGoal"};
  for (AbstractStateId sigma = 0; sigma < every.num_abstract_states(); ++sigma) {
    INFO(every.state_name(sigma));
    if (sigma == every.sigma_of(4))  // the goal's own sigma
      CHECK(every.abstract_actions(sigma).empty());
    else
      CHECK(action_names(every, every.abstract_actions(sigma)) == a_ab);
  }
  CHECK(every.mean_abstract_actions() > members_only.mean_abstract_actions());
  // The corridor cannot see empty space: ruled out there, kept in the rooms.
  all.explore_except = {{"inCorridor", "goToEmptyAppGoal"}};
  const Abstraction paper_like(nav.model, {}, all);
  for (const rmdp::StateId s : {0u, 1u, 2u, 3u, 9u})
    CHECK(action_names(paper_like, paper_like.abstract_actions(paper_like.sigma_of(s))) == a_ab);
  for (const rmdp::StateId s : {5u, 6u, 7u, 8u, 10u})
    CHECK(action_names(paper_like, paper_like.abstract_actions(paper_like.sigma_of(s))) ==
          std::vector<std::string>{"goToDoorAppGoal(X)", "goToDoorAwayGoal(X)"});
}

TEST_CASE("explore_except rules actions out of the instantiable ones and of explore_by's groups",
          "[abstraction][explore]") {
  const test::Navigation nav;
  const Abstraction members_only(nav.model);
  AbstractionSettings except;
  except.explore_except = {{"inRoom", "goToEmptyAppGoal"}};
  const Abstraction a(nav.model, {}, except);
  CHECK(action_names(a, a.abstract_actions(a.sigma_of(1))) ==
        std::vector<std::string>{"goToDoorAppGoal(X)"});
  CHECK(action_names(a, a.abstract_actions(a.sigma_of(0))) ==
        std::vector<std::string>{"goToDoorAppGoal(X)"});
  // Corridor sigmas have no inRoom atom: what their members allow, as without the exclusion.
  for (const rmdp::StateId s : {5u, 6u, 7u, 8u, 10u})
    CHECK(action_names(a, a.abstract_actions(a.sigma_of(s))) ==
          action_names(members_only, members_only.abstract_actions(members_only.sigma_of(s))));
  // After explore_by's grouping: every corridor sigma explores the corridor's actions but one.
  AbstractionSettings grouped;
  grouped.explore_by = {"inRoom", "inCorridor"};
  grouped.explore_except = {{"inCorridor", "goToDoorAwayGoal"}};
  const Abstraction g(nav.model, {}, grouped);
  for (const rmdp::StateId s : {5u, 6u, 7u, 8u, 10u})
    CHECK(action_names(g, g.abstract_actions(g.sigma_of(s))) ==
          std::vector<std::string>{"goToDoorAppGoal(X)"});
  // An exclusion that leaves a sigma nothing to explore is an error naming the sigma; the goal's
  // sigma, which explores nothing anyway, is no such case.
  AbstractionSettings empty;
  empty.explore_except = {{"nearGoal", "goToDoorAppGoal"}, {"nearGoal", "goToEmptyAppGoal"}};
  try {
    const Abstraction none(nav.model, {}, empty);
    FAIL("no error");
  } catch (const SettingsError& e) {
    CHECK(e.setting() == "AbstractionSettings::explore_except");
    CHECK_THAT(e.problem(), Contains("'inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal'"));
  }
  empty.explore_except.pop_back();
  const Abstraction one_left(nav.model, {}, empty);
  CHECK(action_names(one_left, one_left.abstract_actions(one_left.sigma_of(0))) ==
        std::vector<std::string>{"goToEmptyAppGoal"});
}
