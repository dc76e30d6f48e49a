// Studies: run ids from the resolved settings, what those settings hold, and stages.

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "rmdp/5_applications/experiment/study.hpp"
#include "study_fixture.hpp"

using namespace rmdp::experiment;
using rmdp::test::StudyFixture;
using rmdp::test::two_parts;

TEST_CASE("a run's id is the SHA-256 of its resolved settings, 16 hex digits",
          "[experiment][experiment_file][study]") {
  StudyFixture f;
  const Study study = f.read(two_parts);
  std::set<std::string> distinct;
  for (const RunSpec& run : study.runs) {
    CHECK(run.id == rmdp::test::sha256_hex(resolved_settings_json(study, run)).substr(0, 16));
    CHECK(run.id.find_first_not_of("0123456789abcdef") == std::string::npos);
    distinct.insert(run.id);
  }
  CHECK(distinct.size() == study.runs.size());
}

TEST_CASE("chains of transfer take one stage per link", "[experiment][experiment_file][study]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "chain"
runs = 1
[[domain]]
file = "a.rmdp"
tasks = { goal = [1, 2] }
[[algorithm]]
name = "third"
algorithm = "s2l"
transfer = { from = "second", tasks = "all" }
[[algorithm]]
name = "second"
algorithm = "s2l"
transfer = { from = "first" }
[[algorithm]]
name = "first"
algorithm = "active"
)");
  CHECK(study.num_stages() == 3);
  std::vector<std::string> order;
  for (const RunSpec& run : study.runs)
    if (order.empty() || order.back() != run.part) order.push_back(run.part);
  CHECK(order == std::vector<std::string>{"first", "second", "third"});
  CHECK(study.runs.back().stage == 2);
  CHECK(study.runs[2].save_abstract_policy);  // second: a target and a source
}

TEST_CASE("the resolved settings hold what determines a run's results, canonically",
          "[experiment][study]") {
  const std::string file = R"(
[experiment]
name = "resolved"
seed = 5
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [1, 2] }
[[algorithm]]
name = "learned"
algorithm = "active"
explore_by = ["inRoom"]
[[algorithm]]
name = "reuse"
algorithm = "s2l"
discount = 0.9
transfer = { from = "learned" }
)";
  StudyFixture f;
  const Study study = f.read(file);
  REQUIRE(study.runs.size() == 8);
  const RunSpec& run = study.runs[5];  // reuse, task 0, run 1
  REQUIRE(run.part == "reuse");
  const std::string text = resolved_settings_json(study, run);
  // Sorted keys and no spaces: the same settings always give the same bytes.
  CHECK(text.find(' ') == std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j.dump() == text);
  CHECK(j.at("domain_sha256") == study.tasks[0].domain_sha256);
  CHECK(j.at("task_parameters") == nlohmann::json{{"goal", "1"}});
  CHECK(j.at("part") == "reuse");
  CHECK(j.at("algorithm") == "s2l");
  CHECK(j.at("discount") == 0.9);
  CHECK(j.at("max_steps").is_null());
  CHECK(j.at("initial_temperature") == 10.0);
  CHECK(j.at("run") == 1);
  CHECK(j.at("seed") == std::to_string(rmdp::derive_seed(5, 0)));
  CHECK(j.at("abstraction").at("abstracted_types").is_null());
  CHECK(j.at("sources") == nlohmann::json{study.runs[3].id});  // learned, task 1, run 1
  const nlohmann::json source = nlohmann::json::parse(resolved_settings_json(study, study.runs[0]));
  CHECK(source.at("discount").is_null());  // the task's
  CHECK(source.at("abstraction").at("explore_by") == nlohmann::json{"inRoom"});
  // Nothing of where the files live: the same study elsewhere has the same ids.
  CHECK(text.find(f.folder.path().string()) == std::string::npos);
  StudyFixture elsewhere;
  const Study moved = elsewhere.read(file);
  for (std::size_t i = 0; i < study.runs.size(); ++i) CHECK(moved.runs[i].id == study.runs[i].id);
}

TEST_CASE("the ids of default runs do not change when new settings are added",
          "[experiment][study][compatibility]") {
  // Pins compatibility: existing study folders resume only while their runs keep their ids, so
  // a setting added later enters the resolved settings only when it differs from its default.
  // These literals were computed before explore_all and explore_except existed; do not update
  // them to make a change pass.
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "pinned"
seed = 7
runs = 1
[[domain]]
file = "a.rmdp"
tasks = { goal = [1, 2] }
[[algorithm]]
name = "learned"
algorithm = "passive"
explore_by = ["inRoom"]
[[algorithm]]
name = "reuse"
algorithm = "s2l"
transfer = { from = "learned" }
)");
  REQUIRE(study.runs.size() == 4);
  CHECK(study.runs[0].id == "c14bab51c94b3ce9");  // learned, goal 1
  CHECK(study.runs[1].id == "8f8d705b189df529");  // learned, goal 2
  CHECK(study.runs[2].id == "9903f98b61161741");  // reuse, goal 1
  CHECK(study.runs[3].id == "cf4aee0d5ea60124");  // reuse, goal 2
  const nlohmann::json j = nlohmann::json::parse(resolved_settings_json(study, study.runs[2]));
  CHECK_FALSE(j.at("abstraction").contains("explore_all"));
  CHECK_FALSE(j.at("abstraction").contains("explore_except"));
}

TEST_CASE("explore_all and explore_except enter the resolved settings when they are set",
          "[experiment][study]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "explore"
runs = 1
[[domain]]
file = "a.rmdp"
tasks = { goal = 1 }
[[algorithm]]
name = "all"
algorithm = "passive"
explore_all = [false, true]
[[algorithm]]
name = "except"
algorithm = "active"
explore_except = [[], ["inRoom:goToMarkerAppGoal"], ["inRoom:goToMarkerAppGoal", "inCorridor:goToEmptyAppGoal"]]
)");
  REQUIRE(study.runs.size() == 5);
  std::set<std::string> ids;
  for (const RunSpec& run : study.runs) ids.insert(run.id);
  CHECK(ids.size() == 5);
  const auto abstraction_of = [&](std::size_t i) {
    return nlohmann::json::parse(resolved_settings_json(study, study.runs[i])).at("abstraction");
  };
  std::map<std::string, std::vector<nlohmann::json>> seen;
  for (std::size_t i = 0; i < study.runs.size(); ++i)
    seen[study.runs[i].part].push_back(abstraction_of(i));
  REQUIRE(seen["all"].size() == 2);
  REQUIRE(seen["except"].size() == 3);
  std::set<std::string> all_values, except_values;
  for (const nlohmann::json& a : seen["all"]) {
    CHECK_FALSE(a.contains("explore_except"));
    all_values.insert(a.contains("explore_all") ? a.at("explore_all").dump() : "absent");
  }
  CHECK(all_values == std::set<std::string>{"absent", "true"});
  for (const nlohmann::json& a : seen["except"]) {
    CHECK_FALSE(a.contains("explore_all"));
    except_values.insert(a.contains("explore_except") ? a.at("explore_except").dump() : "absent");
  }
  CHECK(except_values ==
        std::set<std::string>{"absent", R"(["inRoom:goToMarkerAppGoal"])",
                              R"(["inRoom:goToMarkerAppGoal","inCorridor:goToEmptyAppGoal"])"});
  for (const RunSpec& run : study.runs)
    if (run.part == "all") CHECK(run.abstraction.explore_except.empty());
}
