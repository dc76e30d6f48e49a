#include <catch2/catch.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "models.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;
using Catch::Matchers::Contains;

namespace {

// The field a SettingsError of resolve() names, or "no error".
std::string setting_of_error(const AbstractionSettings& s, const model::Vocabulary& v,
                             const std::vector<bool>& observed = {}) {
  try {
    resolve(s, v, observed);
  } catch (const SettingsError& e) {
    return e.setting();
  }
  return "no error";
}

}  // namespace

TEST_CASE("settings: the names of the semantics, substitutions and action variables",
          "[settings]") {
  CHECK(semantics_from_name("variant") == Semantics::variant);
  CHECK(semantics_from_name("core") == Semantics::core);
  CHECK(substitution_from_name("plain") == Substitution::plain);
  CHECK(substitution_from_name("injective") == Substitution::injective);
  CHECK(action_variables_from_name("fresh") == ActionVariables::fresh);
  CHECK(action_variables_from_name("linked") == ActionVariables::linked);
  CHECK_FALSE(semantics_from_name("existential"));
  CHECK_FALSE(semantics_from_name("Variant"));
  CHECK_FALSE(substitution_from_name("bijective"));
  CHECK_FALSE(action_variables_from_name("loose"));
  CHECK_FALSE(action_variables_from_name(""));
  // to_string prints the names back.
  for (const Semantics x : {Semantics::variant, Semantics::core})
    CHECK(semantics_from_name(to_string(x)) == x);
  for (const Substitution x : {Substitution::plain, Substitution::injective})
    CHECK(substitution_from_name(to_string(x)) == x);
  for (const ActionVariables x : {ActionVariables::fresh, ActionVariables::linked})
    CHECK(action_variables_from_name(to_string(x)) == x);
  CHECK(std::string(to_string(Semantics::core)) == "core");
  CHECK(std::string(to_string(Substitution::injective)) == "injective");
  CHECK(std::string(to_string(ActionVariables::linked)) == "linked");
  CHECK(AbstractionSettings{}.action_variables == ActionVariables::fresh);
}

TEST_CASE("an abstracted type covers its subtypes through any of their supertypes", "[settings]") {
  // landing < cell, level: abstracting level abstracts the landings, not the other cells.
  model::Vocabulary v;
  const TypeId cell = v.add_type("cell");
  const TypeId level = v.add_type("level");
  const TypeId landing = v.add_type("landing", cell);
  v.add_supertype(landing, level);
  const ConstantId c1 = v.add_constant("c1", cell);
  const ConstantId l1 = v.add_constant("l1", landing);
  const ConstantId top = v.add_constant("top", level);
  v.add_predicate("at", model::PredicateKind::state, {cell});
  AbstractionSettings s;
  s.abstracted_types = std::vector<std::string>{"level"};
  const DescriptionView view = resolve(s, v);
  CHECK(view.abstracted_constant[l1]);
  CHECK(view.abstracted_constant[top]);
  CHECK_FALSE(view.abstracted_constant[c1]);
  s.abstracted_types = std::vector<std::string>{"cell"};
  CHECK(resolve(s, v).abstracted_constant[l1]);
  CHECK_FALSE(resolve(s, v).abstracted_constant[top]);
}

TEST_CASE("settings resolve against the vocabulary and the observed mask", "[settings][errors]") {
  const auto v = test::navigation_vocabulary();
  AbstractionSettings s;
  DescriptionView all = resolve(s, *v);
  CHECK(std::all_of(all.abstracted_constant.begin(), all.abstracted_constant.end(),
                    [](bool b) { return b; }));
  s.abstracted_types = std::vector<std::string>{"door"};
  DescriptionView doors = resolve(s, *v);
  CHECK(doors.abstracted_constant[*v->find_constant("d1")]);
  CHECK_FALSE(doors.abstracted_constant[*v->find_constant("r1")]);
  s.abstracted_types = std::vector<std::string>{"object"};  // a supertype covers its subtypes
  CHECK(resolve(s, *v).abstracted_constant[*v->find_constant("r1")]);
  s.abstracted_types = std::vector<std::string>{"door", "planet"};
  CHECK_THROWS_WITH(resolve(s, *v), Contains("unknown type 'planet'") && Contains("room"));
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::abstracted_types");
  s.abstracted_types.reset();
  s.left_out_predicates = {"nearGoal"};
  CHECK_FALSE(resolve(s, *v).is_described(*v->find_predicate("nearGoal")));
  CHECK(resolve(s, *v).is_described(*v->find_predicate("inRoom")));
  s.left_out_predicates = {"flies"};
  CHECK_THROWS_WITH(resolve(s, *v), Contains("unknown predicate 'flies'"));
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::left_out_predicates");
  s.left_out_predicates = {"goToEmptyAppGoal"};
  CHECK_THROWS_WITH(resolve(s, *v), Contains("'goToEmptyAppGoal' is an action predicate"));
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::left_out_predicates");
  s.left_out_predicates.clear();
  std::vector<bool> observed(v->num_predicates(), true);
  observed[*v->find_predicate("awayGoal")] = false;
  CHECK_FALSE(resolve(s, *v, observed).is_described(*v->find_predicate("awayGoal")));
  CHECK_FALSE(resolve(s, *v, observed).is_described(*v->find_predicate("goToEmptyAppGoal")));
  CHECK_THROWS_AS(resolve(s, *v, std::vector<bool>(2, true)), std::invalid_argument);
}

TEST_CASE("settings: explore_by names predicates of the description", "[settings][errors]") {
  const auto v = test::navigation_vocabulary();
  AbstractionSettings s;
  s.explore_by = {"inRoom", "inCorridor"};
  CHECK(setting_of_error(s, *v) == "no error");
  CHECK(resolve(s, *v).explore_context[*v->find_predicate("inRoom")]);
  CHECK_FALSE(resolve(s, *v).explore_context[*v->find_predicate("seeDoor")]);
  s.explore_by = {"inKitchen"};
  CHECK_THROWS_WITH(resolve(s, *v), Contains("unknown predicate 'inKitchen'"));
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::explore_by");
  s.explore_by = {"nearGoal"};
  s.left_out_predicates = {"nearGoal"};
  CHECK_THROWS_WITH(resolve(s, *v),
                    Contains("'nearGoal'") && Contains("not part of the description"));
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::explore_by");
}

TEST_CASE("settings: the text form of an explore_except entry", "[settings][explore]") {
  const ExploreExclusion e{"inRoom", "goToMarkerAppGoal"};
  CHECK(to_string(e) == "inRoom:goToMarkerAppGoal");
  CHECK(explore_exclusion_from_string("inRoom:goToMarkerAppGoal") == e);
  CHECK(explore_exclusion_from_string(to_string(ExploreExclusion{"a", "b"})) ==
        ExploreExclusion{"a", "b"});
  for (const char* bad : {"", ":", "inRoom", "inRoom:", ":goToMarkerAppGoal", "a:b:c", "a::b"}) {
    INFO(bad);
    CHECK_FALSE(explore_exclusion_from_string(bad));
  }
  CHECK_FALSE(AbstractionSettings{}.explore_all);
  CHECK(AbstractionSettings{}.explore_except.empty());
}

TEST_CASE("settings: explore_except pairs a described state predicate with an action predicate",
          "[settings][errors][explore]") {
  const auto v = test::navigation_vocabulary();
  AbstractionSettings s;
  s.explore_except = {{"inCorridor", "goToEmptyAppGoal"}, {"nearGoal", "goToDoorAwayGoal"}};
  CHECK(setting_of_error(s, *v) == "no error");
  CHECK(resolve(s, *v).explore_exclusions ==
        std::vector<std::pair<PredicateId, PredicateId>>{
            {*v->find_predicate("inCorridor"), *v->find_predicate("goToEmptyAppGoal")},
            {*v->find_predicate("nearGoal"), *v->find_predicate("goToDoorAwayGoal")}});
  CHECK(resolve(AbstractionSettings{}, *v).explore_exclusions.empty());
  const auto error_of = [&](ExploreExclusion e, std::vector<std::string> left_out = {}) {
    AbstractionSettings bad;
    bad.explore_except = {std::move(e)};
    bad.left_out_predicates = std::move(left_out);
    CHECK(setting_of_error(bad, *v) == "AbstractionSettings::explore_except");
    try {
      resolve(bad, *v);
    } catch (const SettingsError& x) {
      return x.problem();
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of({"inKitchen", "goToEmptyAppGoal"}),
             Contains("unknown predicate 'inKitchen'") && Contains("'inKitchen:goToEmptyAppGoal'"));
  CHECK_THAT(error_of({"inRoom", "goToKitchen"}), Contains("unknown action 'goToKitchen'"));
  CHECK_THAT(error_of({"inRoom", "seeDoor"}), Contains("'seeDoor'") && Contains("not an action"));
  CHECK_THAT(error_of({"goToEmptyAppGoal", "goToDoorAppGoal"}),
             Contains("not part of the description"));
  CHECK_THAT(error_of({"nearGoal", "goToDoorAppGoal"}, {"nearGoal"}),
             Contains("not part of the description"));
}

TEST_CASE("settings: explore_all excludes explore_by and linked action variables",
          "[settings][errors][explore]") {
  const auto v = test::navigation_vocabulary();
  AbstractionSettings s;
  s.explore_all = true;
  CHECK(setting_of_error(s, *v) == "no error");
  s.explore_by = {"inRoom"};
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::explore_by");
  CHECK_THROWS_WITH(resolve(s, *v),
                    Contains("no effect") && Contains("(AbstractionSettings::explore_all)"));
  s.explore_by.clear();
  s.action_variables = ActionVariables::linked;
  CHECK(setting_of_error(s, *v) == "AbstractionSettings::explore_all");
  s.explore_all = false;
  s.explore_by = {"inRoom"};
  CHECK(setting_of_error(s, *v) == "no error");
}
