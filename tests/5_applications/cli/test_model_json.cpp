// The JSON export of `rmdp compile` (docs/model-json.md) on a hand-built model.

#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "model_json.hpp"
#include "support/small_models.hpp"

using nlohmann::json;
using rmdp::cli::write_model_json;

namespace {

rmdp::model::Task chain_task(std::size_t n) {
  rmdp::model::TabularRmdp model = rmdp::test::make_chain(n, 0.75, 0.9);
  std::vector<bool> observed(model.vocabulary().num_predicates(), false);
  observed[*model.vocabulary().find_predicate("at")] = true;
  return rmdp::model::Task{"chain", {{"goal", "s2"}, {"size", "3"}}, std::move(model), observed};
}

json export_json(const rmdp::model::Task& task) {
  std::ostringstream out;
  write_model_json(out, task);
  return json::parse(out.str());  // throws on invalid JSON
}

}  // namespace

TEST_CASE("the export header names the format, the domain and the task", "[cli][json]") {
  const json j = export_json(chain_task(3));
  CHECK(j.at("format") == "rmdp-model");
  CHECK(j.at("format_version") == 2);
  CHECK_FALSE(j.contains("version"));
  CHECK(j.at("domain") == "chain");
  CHECK(j.at("parameters") == json{{"goal", "s2"}, {"size", "3"}});
  CHECK(j.at("discount").get<double>() == 0.9);
  CHECK(j.at("horizon") == 1000);
}

TEST_CASE("the export lists the vocabulary", "[cli][json]") {
  const json v = export_json(chain_task(3)).at("vocabulary");
  CHECK(v.at("types") == json::parse(R"j([{"name": "cell", "supertype": null}])j"));
  REQUIRE(v.at("constants").size() == 3);
  CHECK(v.at("constants")[2] == json{{"name", "s2"}, {"type", "cell"}});
  CHECK(v.at("predicates") == json::parse(R"j([
    {"name": "at", "kind": "state", "arguments": ["cell"], "observed": true},
    {"name": "right", "kind": "action", "arguments": [], "observed": false},
    {"name": "stay", "kind": "action", "arguments": [], "observed": false}])j"));
}

TEST_CASE("a type with several supertypes lists them instead of one supertype", "[cli][json]") {
  rmdp::test::ChainVocabulary v(2);
  const rmdp::TypeId cell = *v.vocabulary->find_type("cell");
  const rmdp::TypeId level = v.vocabulary->add_type("level");
  const rmdp::TypeId landing = v.vocabulary->add_type("landing", cell);
  v.vocabulary->add_supertype(landing, level);
  rmdp::model::TabularRmdpBuilder b(v.states, v.actions);
  b.add_state(v.state(0), 0.0, false);
  b.add_state(v.state(1), 1.0, true);
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  b.add_transition(0, 0, 1, 1.0);
  b.set_initial({1.0, 0.0});
  b.set_discount(0.9);
  b.set_horizon(10);
  std::vector<bool> observed(v.vocabulary->num_predicates(), true);
  const rmdp::model::Task task{"lift", {}, b.build(), observed};
  CHECK(export_json(task).at("vocabulary").at("types") == json::parse(R"j([
    {"name": "cell", "supertype": null},
    {"name": "level", "supertype": null},
    {"name": "landing", "supertypes": ["cell", "level"]}])j"));
}

TEST_CASE("the export has every state, action, initial probability and transition", "[cli][json]") {
  const auto task = chain_task(3);
  const auto& model = task.model;
  const json j = export_json(task);

  const json& states = j.at("states");
  REQUIRE(states.size() == model.num_states());
  CHECK(states[0] ==
        json::parse(R"j({"id": 0, "atoms": ["at(s0)"], "reward": 0.0, "goal": false})j"));
  CHECK(states[2] ==
        json::parse(R"j({"id": 2, "atoms": ["at(s2)"], "reward": 1.0, "goal": true})j"));

  CHECK(j.at("actions") ==
        json::parse(R"j([{"id": 0, "atom": "right"}, {"id": 1, "atom": "stay"}])j"));
  CHECK(j.at("initial") == json::parse(R"j([{"state": 0, "probability": 1.0}])j"));

  const json& transitions = j.at("transitions");
  REQUIRE(transitions.size() == model.num_pairs());
  std::size_t outcomes = 0;
  for (std::size_t p = 0; p < transitions.size(); ++p) {
    const json& row = transitions[p];
    const auto s = row.at("state").get<rmdp::StateId>();
    const auto a = row.at("action").get<rmdp::ActionId>();
    REQUIRE(model.pair_index(s, a) == p);  // rows in pair order
    const auto expected = model.outcomes(p);
    REQUIRE(row.at("outcomes").size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const json& o = row.at("outcomes")[k];
      CHECK(o.at("next") == expected[k].state);
      CHECK(o.at("probability").get<double>() == expected[k].probability);  // round-trips exactly
      CHECK(o.at("reward").get<double>() == expected[k].reward);
    }
    outcomes += expected.size();
  }
  CHECK(outcomes == model.num_transitions());
  CHECK(transitions[0] == json::parse(R"j({"state": 0, "action": 0, "outcomes": [
    {"next": 0, "probability": 0.25, "reward": 0.0}, {"next": 1, "probability": 0.75, "reward": 0.0}]})j"));
}

TEST_CASE("the export writes one row per line", "[cli][json]") {
  std::ostringstream out;
  write_model_json(out, chain_task(4));
  const std::string text = out.str();
  CHECK(text.starts_with("{\n  \"format\": \"rmdp-model\",\n  \"format_version\": 2,\n"));
  CHECK(text.find("\n    {\"id\":1,\"atoms\":[\"at(s1)\"],\"reward\":0.0,\"goal\":false},\n") !=
        std::string::npos);
  CHECK(text.ends_with("\n  ]\n}\n"));
}

TEST_CASE("the export of a model with no parameters and a spread b0", "[cli][json]") {
  rmdp::test::ChainVocabulary v(3);
  rmdp::model::TabularRmdpBuilder b(v.states, v.actions);
  for (std::size_t i = 0; i < 3; ++i) b.add_state(v.state(i), 0.0, i == 2);
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  b.add_transition(0, 0, 2, 1.0);
  b.add_transition(1, 0, 2, 1.0, -0.5);
  b.set_initial({0.5, 0.5, 0.0});
  auto task = rmdp::model::Task{"d", {}, b.build(), {}};
  const json j = export_json(task);
  CHECK(j.at("parameters") == json::object());
  CHECK(j.at("initial") ==
        json::parse(R"j([{"state": 0, "probability": 0.5}, {"state": 1, "probability": 0.5}])j"));
  CHECK(j.at("vocabulary").at("predicates")[0].at("observed") == false);  // no observed list given
  CHECK(j.at("transitions")[1].at("outcomes")[0].at("reward") == -0.5);   // R(s') + R(s, a, s')
}
