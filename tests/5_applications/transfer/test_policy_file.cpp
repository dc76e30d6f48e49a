// Abstract policy files: save -> load round trips that keep every value bit-exact and every byte
// of the layout, and every kind of bad file the loader must refuse.

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <nlohmann/json.hpp>

#include "policy_fixtures.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"

using namespace rmdp;
using namespace rmdp::transfer;
using namespace rmdp::test;
using abstraction::AbstractActionId;
using abstraction::Abstraction;
using abstraction::AbstractionSettings;
using abstraction::AbstractStateId;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

TEST_CASE("save and load on the same task keep every value bit-exact and every byte",
          "[transfer]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path file = fresh_dir("roundtrip") / "goal-c14.policy.json";
  save_policy_file(src.record, file);
  const AbstractPolicyRecord loaded = load_policy_file(file);

  CHECK(loaded.format_version == 2);
  CHECK(loaded.domain == "keys_doors");
  CHECK(loaded.task == src.task.parameters);
  CHECK(loaded.settings.abstracted_types == std::nullopt);
  REQUIRE(loaded.states.size() == src.abs.num_abstract_states());
  std::size_t nonzero = 0;
  for (AbstractStateId sigma = 0; sigma < src.abs.num_abstract_states(); ++sigma) {
    const StateEntry& e = loaded.states[sigma];
    CHECK(e.state == src.abs.state_name(sigma));
    const auto alphas = src.abs.abstract_actions(sigma);
    REQUIRE(e.actions.size() == alphas.size());
    for (std::size_t k = 0; k < alphas.size(); ++k) {
      CHECK(e.actions[k].action == src.abs.action_name(alphas[k]));
      CHECK(std::bit_cast<std::uint64_t>(e.actions[k].q) ==
            std::bit_cast<std::uint64_t>(src.q(sigma, alphas[k])));
      nonzero += src.q(sigma, alphas[k]) != 0.0;
    }
  }
  CHECK(nonzero > 0);  // something was learned, so the values are not all the trivial 0.0
  CHECK(loaded.states == src.record.states);  // the greedy sets too

  // Saving what was loaded writes the same bytes.
  const fs::path again = file.parent_path() / "again.json";
  save_policy_file(loaded, again);
  CHECK(read_text(again) == read_text(file));
}

TEST_CASE("a file of format version 1 (key \"version\") is still read, and saved as it was",
          "[transfer]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path dir = fresh_dir("version1");
  save_policy_file(src.record, dir / "current.json");
  const std::string current = read_text(dir / "current.json");
  const fs::path old = dir / "old.json";
  write_replaced(old, current, "\"format_version\": 2,", "\"version\": 1,");
  const AbstractPolicyRecord loaded = load_policy_file(old);
  CHECK(loaded.format_version == 1);
  CHECK(loaded.states == src.record.states);
  save_policy_file(loaded, dir / "again.json");
  CHECK(read_text(dir / "again.json") == read_text(old));
  // Each version has its own key; a mixture is refused, naming the key.
  write_replaced(old, current, "\"format_version\": 2,", "\"version\": 2,");
  require_policy_error([&] { load_policy_file(old); }, old,
                       "format version 2 names its version \"format_version\", not \"version\"");
  write_replaced(old, current, "\"format_version\": 2,", "\"format_version\": 1,");
  require_policy_error([&] { load_policy_file(old); }, old,
                       "format version 1 names its version \"version\", not \"format_version\"");
  write_replaced(old, current, "\"format_version\": 2,", "\"format_version\": 2, \"version\": 1,");
  require_policy_error([&] { load_policy_file(old); }, old,
                       "unknown field \"version\" in the top level");
}

TEST_CASE("policy_file_text is the saved file's bytes, validated first", "[transfer]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path file = fresh_dir("text") / "p.json";
  save_policy_file(src.record, file);
  CHECK(policy_file_text(src.record, file) == read_text(file));
  AbstractPolicyRecord broken = src.record;
  broken.format_version = 3;
  require_policy_error([&] { policy_file_text(broken, "named.json"); }, "named.json",
                       "format version 3 is not supported");
}

TEST_CASE("hard doubles and ties survive a round trip", "[transfer]") {
  const domain::CompiledTask task = compile_corridor();
  const Abstraction abs = abstraction::abstract_task(task);
  REQUIRE(abs.num_abstract_states() == 2);
  const AbstractStateId far = *abs.find_state("at(X)"), near = *abs.find_state("at(X) ∧ nearGoal");
  const AbstractActionId left = *abs.find_action("left"), right = *abs.find_action("right");
  const std::vector<double> hard = {0.1,
                                    1.0 / 3.0,
                                    -0.0,
                                    5e-324,
                                    2.2250738585072014e-308,
                                    1.7976931348623157e308,
                                    -1.7976931348623157e308,
                                    std::nextafter(1.0, 2.0),
                                    0.7 - 1e-17,
                                    123456789.123456789};
  const fs::path dir = fresh_dir("doubles");
  for (std::size_t i = 0; i + 1 < hard.size(); ++i) {
    learn::QFunction q(2, 2);
    q(far, left) = hard[i];
    q(far, right) = hard[i + 1];
    q(near, left) = hard[i];
    q(near, right) = hard[i];  // a tie: both are greedy
    const fs::path file = dir / ("q" + std::to_string(i) + ".json");
    save_policy_file(make_policy_record(abs, q, task.domain_name, task.parameters), file);
    const AbstractPolicyRecord r = load_policy_file(file);
    std::size_t compared = 0;
    for (const StateEntry& e : r.states)
      for (const ActionValue& a : e.actions) {
        const double original = q(*abs.find_state(e.state), *abs.find_action(a.action));
        CHECK(std::bit_cast<std::uint64_t>(a.q) == std::bit_cast<std::uint64_t>(original));
        ++compared;
      }
    CHECK(compared == abs.abstract_actions(near).size() + abs.abstract_actions(far).size());
    const agents::PastPolicy past = bind_past_policy(r, abs, "corridor", file).policy;
    CHECK(to_vector(past.greedy(near)).size() == abs.abstract_actions(near).size());
    CHECK(to_vector(past.greedy(far)) == expected_greedy(abs, q, far));
  }
}

TEST_CASE("bad policy files are refused with the file name and the reason, never loaded in part",
          "[transfer][errors]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path dir = fresh_dir("bad");
  const fs::path good = dir / "good.json";
  save_policy_file(src.record, good);
  const std::string text = read_text(good);
  const fs::path bad = dir / "bad.json";
  const auto load_bad = [&] { load_policy_file(bad); };
  // Edits the file as JSON (keys stay in order), writes it to `bad`.
  const auto edited = [&](auto&& edit) {
    Json j = Json::parse(text);
    edit(j);
    write_text(bad, j.dump(2));
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    write_replaced(bad, text, from, to);
  };

  SECTION("a newer format version") {
    replaced("\"format_version\": 2,", "\"format_version\": 3,");
    require_policy_error(load_bad, bad,
                         "format version 3 is newer than this build reads (up to 2)");
  }
  SECTION("a version that is not a positive integer") {
    replaced("\"format_version\": 2,", "\"format_version\": 2.0,");
    require_policy_error(load_bad, bad, "\"format_version\" is not an integer");
    replaced("\"format_version\": 2,", "\"format_version\": 0,");
    require_policy_error(load_bad, bad, "format version 0 is not a valid version");
  }
  SECTION("another format") {
    replaced("\"rmdp-abstract-policy\"", "\"rmdp-model\"");
    require_policy_error(load_bad, bad,
                         "not an abstract policy file: \"format\" is \"rmdp-model\"");
  }
  SECTION("a truncated file") {
    write_text(bad, text.substr(0, text.size() / 2));
    require_policy_error(load_bad, bad, "not valid JSON (truncated or corrupted?)");
    write_text(bad, "");
    require_policy_error(load_bad, bad, "is empty");
  }
  SECTION("corrupted JSON") {
    std::string t = text;
    t[t.find(':')] = ';';
    write_text(bad, t);
    require_policy_error(load_bad, bad, "not valid JSON");
  }
  SECTION("a JSON error names its line and column, not the parser's internals") {
    write_text(bad, "{\n  \"format\": \"rmdp-abstract-policy\",\n  \"version\" 1\n}\n");
    require_policy_error(
        load_bad, bad,
        "line 3, column 13: not valid JSON (truncated or corrupted?): syntax error while parsing "
        "object separator - unexpected number literal; expected ':'");
    try {
      load_policy_file(bad);
    } catch (const PolicyFileError& e) {
      CHECK(std::string(e.what()).find("json.exception") == std::string::npos);
    }
  }
  SECTION("a FIFO is refused, not read until it ends") {
    fs::remove(bad);
    REQUIRE(::mkfifo(bad.c_str(), 0600) == 0);
    require_policy_error(load_bad, bad, "is not a regular file");
  }
  SECTION("NaN, infinity and null values") {
    const std::string first_q = "\"q\": ";
    const std::size_t at = text.find(first_q) + first_q.size();
    const std::size_t end = text.find('}', at);
    for (const std::string& v : {std::string("NaN"), std::string("nan"), std::string("Infinity")}) {
      write_text(bad, text.substr(0, at) + v + text.substr(end));
      require_policy_error(load_bad, bad, "not valid JSON");
    }
    write_text(bad, text.substr(0, at) + "1e999" + text.substr(end));
    require_policy_error(load_bad, bad, "a number out of range");
    write_text(bad, text.substr(0, at) + "null" + text.substr(end));
    require_policy_error(load_bad, bad, ".q (state ");
    require_policy_error(load_bad, bad, "is not a number");
  }
  SECTION("a duplicate sigma") {
    edited([](Json& j) { j["states"].push_back(j["states"][0]); });
    require_policy_error(load_bad, bad,
                         "duplicate state \"" + src.record.states[0].state + "\" at states[" +
                             std::to_string(src.record.states.size()) + "]");
  }
  SECTION("a duplicate key") {
    replaced("\"domain\": \"keys_doors\",",
             "\"domain\": \"keys_doors\",\n  \"domain\": \"keys_doors\",");
    require_policy_error(load_bad, bad, "duplicate key \"domain\" in one object");
  }
  SECTION("missing fields") {
    for (const char* key : {"domain", "task", "abstraction", "states", "format_version"}) {
      edited([&](Json& j) { j.erase(key); });
      require_policy_error(load_bad, bad,
                           std::string("missing field \"") + key + "\" in the top level");
    }
    edited([](Json& j) { j["states"][0].erase("greedy"); });
    require_policy_error(load_bad, bad, "missing field \"greedy\" in states[0]");
    edited([](Json& j) { j["states"][0]["actions"][0].erase("q"); });
    require_policy_error(load_bad, bad, "missing field \"q\" in states[0].actions[0]");
    edited([](Json& j) { j["abstraction"].erase("semantics"); });
    require_policy_error(load_bad, bad, "missing field \"semantics\" in \"abstraction\"");
  }
  SECTION("wrong types and unknown fields") {
    edited([](Json& j) { j["states"] = Json::object(); });
    require_policy_error(load_bad, bad, "\"states\" is not an array");
    edited([](Json& j) { j["states"][0]["state"] = 3; });
    require_policy_error(load_bad, bad, "states[0].state is not a string");
    edited([](Json& j) { j["task"]["goal"] = 14; });
    require_policy_error(load_bad, bad, "task parameter \"goal\" is not a string");
    edited([](Json& j) { j["abstraction"]["semantics"] = "loose"; });
    require_policy_error(load_bad, bad,
                         "in \"abstraction\": unknown semantics 'loose' (expected 'variant' or "
                         "'core')");
    edited([](Json& j) { j["abstraction"]["substitution"] = "bijective"; });
    require_policy_error(load_bad, bad,
                         "in \"abstraction\": unknown substitution 'bijective' (expected 'plain' "
                         "or 'injective')");
    edited([](Json& j) { j["comment"] = "hi"; });
    require_policy_error(load_bad, bad, "unknown field \"comment\" in the top level");
    write_text(bad, "[]");
    require_policy_error(load_bad, bad, "the file is not an object");
  }
  SECTION("a greedy alpha not among the listed actions, or not the maximum") {
    std::size_t two = 0;  // a sigma with two actions
    while (two < src.record.states.size() && src.record.states[two].actions.size() < 2) ++two;
    REQUIRE(two < src.record.states.size());
    edited([](Json& j) { j["states"][0]["greedy"] = Json::array({"unlock(Z)"}); });
    require_policy_error(load_bad, bad, "greedy action \"unlock(Z)\" is not among its actions");
    edited([](Json& j) { j["states"][0]["greedy"] = Json::array(); });
    require_policy_error(load_bad, bad, "is not the set of its actions with the maximal q");
    edited([&](Json& j) {
      Json& actions = j["states"][two]["actions"];
      actions[0]["q"] = -1.0;
      actions[1]["q"] = 2.0;  // the listed greedy set is now wrong
      j["states"][two]["greedy"] = Json::array({actions[0]["action"]});
    });
    require_policy_error(load_bad, bad, "is not the set of its actions with the maximal q");
  }
  SECTION("an alpha listed twice") {
    edited([](Json& j) { j["states"][0]["actions"].push_back(j["states"][0]["actions"][0]); });
    require_policy_error(load_bad, bad, "twice");
  }
  SECTION("a missing file") {
    require_policy_error([&] { load_policy_file(dir / "none.json"); }, dir / "none.json",
                         "cannot be opened for reading");
  }
  // In every section the good file is still good.
  CHECK(load_policy_file(good).states == src.record.states);
}

TEST_CASE("saving fails cleanly: a missing folder, a record that does not validate",
          "[transfer][errors]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path dir = fresh_dir("save");
  const fs::path missing = dir / "no-such-folder" / "p.json";
  require_policy_error([&] { save_policy_file(src.record, missing); }, missing, "cannot write");
  CHECK_FALSE(fs::exists(missing.parent_path()));
  CHECK(fs::is_empty(dir));

  const fs::path file = dir / "p.json";
  save_policy_file(src.record, file);
  const std::string before = read_text(file);
  AbstractPolicyRecord broken = src.record;
  REQUIRE(!broken.states.front().actions.empty());
  broken.states.front().actions.front().q = std::numeric_limits<double>::quiet_NaN();
  require_policy_error([&] { save_policy_file(broken, file); }, file, "is not finite");
  broken = src.record;
  broken.format_version = 3;
  require_policy_error([&] { save_policy_file(broken, file); }, file,
                       "format version 3 is not supported");
  CHECK(read_text(file) == before);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);  // no temporary left behind
}

TEST_CASE(
    "the example of docs/policy-files.md is a loadable file of the corridor, as a run produces it",
    "[transfer][docs]") {
  // The example was written by this test's run (see the doc); the learned values may differ from
  // build to build, the names, the layout and the greedy choices must not.
  const domain::CompiledTask task = compile_corridor();
  const Abstraction abs = abstraction::abstract_task(task);
  const learn::QFunction q = learn_q_ab(task, abs, 300, 17);
  const fs::path dir = fresh_dir("docs");
  const fs::path produced = dir / "corridor.policy.json";
  save_policy_file(make_policy_record(abs, q, task.domain_name, task.parameters), produced);

  const std::string doc = read_text(fs::path(RMDP_SOURCE_DIR) / "docs" / "policy-files.md");
  const std::string marker = "<!-- example: corridor.policy.json -->\n```json\n";
  const std::size_t begin = doc.find(marker);
  REQUIRE(begin != std::string::npos);
  const std::size_t body = begin + marker.size();
  const std::size_t end = doc.find("```", body);
  REQUIRE(end != std::string::npos);
  const fs::path example = dir / "example.json";
  write_text(example, doc.substr(body, end - body));

  const AbstractPolicyRecord from_doc = load_policy_file(example),
                             from_run = load_policy_file(produced);
  CHECK(from_doc.format_version == from_run.format_version);
  CHECK(from_doc.domain == from_run.domain);
  CHECK(from_doc.task == from_run.task);
  REQUIRE(from_doc.states.size() == from_run.states.size());
  for (std::size_t i = 0; i < from_doc.states.size(); ++i) {
    CHECK(from_doc.states[i].state == from_run.states[i].state);
    CHECK(from_doc.states[i].greedy == from_run.states[i].greedy);
    REQUIRE(from_doc.states[i].actions.size() == from_run.states[i].actions.size());
    for (std::size_t k = 0; k < from_doc.states[i].actions.size(); ++k)
      CHECK(from_doc.states[i].actions[k].action == from_run.states[i].actions[k].action);
  }
  const agents::PastPolicy past = bind_past_policy(from_doc, abs, "corridor", example).policy;
  CHECK(to_vector(past.greedy(*abs.find_state("at(X)"))) ==
        std::vector<AbstractActionId>{*abs.find_action("right")});
  // For the record: the file a run writes (copy it into the doc when the format changes).
  UNSCOPED_INFO("produced " << produced);
}
