// Abstract policy files: save -> load -> bind round trips, transfer between two tasks of one
// domain, and every kind of bad file the loader and binder must refuse.

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <sys/stat.h>
#include <nlohmann/json.hpp>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"
#include "support/domain_text.hpp"

using namespace rmdp;
using namespace rmdp::transfer;
using abstraction::AbstractActionId;
using abstraction::Abstraction;
using abstraction::AbstractionSettings;
using abstraction::AbstractStateId;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

domain::CompiledTask compile_shipped(const std::string& name,
                                     const domain::TaskAssignment& task = {}) {
  return domain::compile(
      domain::check(dsl::parse_file(fs::path(RMDP_SOURCE_DIR) / "domains" / name)), task);
}

domain::CompiledTask compile_corridor(const domain::TaskAssignment& task = {}) {
  return domain::compile(domain::check(dsl::parse_text(test::corridor_domain(), "corridor.rmdp")),
                         task);
}

/// Q_ab learned by Sarsa(lambda) over the abstract environment (the active abstraction of Algorithm
/// 2).
learn::QFunction learn_q_ab(const domain::CompiledTask& task, const Abstraction& abs, int episodes,
                            std::uint64_t seed) {
  model::TabularEnvironment concrete(task.model);
  abstraction::AbstractEnvironment env(abs, concrete, seed);
  env.reset(seed);
  learn::SarsaLambda sarsa(env.num_states(), env.num_actions());
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) sarsa.run_episode(env, rng);
  return sarsa.q();
}

/// A fresh, empty folder of its own for each test.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rmdp-test-transfer-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// argmax over abstract_actions(sigma) of Q_ab, computed here independently of the library.
std::vector<AbstractActionId> expected_greedy(const Abstraction& abs, const learn::QFunction& q,
                                              AbstractStateId sigma) {
  std::vector<AbstractActionId> out;
  double best = -std::numeric_limits<double>::infinity();
  for (const AbstractActionId alpha : abs.abstract_actions(sigma))
    best = std::max(best, q(sigma, alpha));
  for (const AbstractActionId alpha : abs.abstract_actions(sigma))
    if (q(sigma, alpha) == best) out.push_back(alpha);
  return out;
}

std::vector<AbstractActionId> to_vector(std::span<const AbstractActionId> s) {
  return {s.begin(), s.end()};
}

/// Expects `f` to throw PolicyFileError whose message names `file` and contains `reason`.
template <class F>
void require_policy_error(F&& f, const fs::path& file, const std::string& reason) {
  try {
    f();
    FAIL("no PolicyFileError; expected: " << reason);
  } catch (const PolicyFileError& e) {
    INFO(e.what());
    CHECK(e.file() == file);
    CHECK(std::string(e.what()).find("\"" + file.string() + "\"") != std::string::npos);
    CHECK(e.reason().find(reason) != std::string::npos);
    const Error& base = e;  // the one type a command line catches
    CHECK(std::string(base.what()).find(reason) != std::string::npos);
  }
}

/// A keys-and-doors task and the policy learned on it, shared by several tests.
struct KeysDoorsSource {
  explicit KeysDoorsSource(const std::string& goal)
      : task(compile_shipped("keys_doors.rmdp", {{"goal", goal}})),
        abs(abstraction::abstract_task(task)),
        q(learn_q_ab(task, abs, 150, 11)),
        record(make_policy_record(abs, q, task.domain_name, task.parameters)) {}
  domain::CompiledTask task;
  Abstraction abs;  // refers to task.model: never copied or moved
  learn::QFunction q;
  AbstractPolicyRecord record;
};

/// Goal c14, beyond both doors.
const KeysDoorsSource& keys_doors_source() {
  static const KeysDoorsSource source("c14");
  return source;
}

}  // namespace

TEST_CASE("save, load and bind on the same task give the greedy sets of Q_ab, values bit-exact",
          "[transfer]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path file = fresh_dir("roundtrip") / "goal-c14.policy.json";
  save_policy_file(src.record, file);
  const AbstractPolicyRecord loaded = load_policy_file(file);

  CHECK(loaded.format_version == 1);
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

  const PastPolicy past = PastPolicy::bind(loaded, src.abs, src.task.domain_name, file);
  REQUIRE(past.num_states() == src.abs.num_abstract_states());
  std::size_t with_actions = 0;
  for (AbstractStateId sigma = 0; sigma < src.abs.num_abstract_states(); ++sigma) {
    INFO(src.abs.state_name(sigma));
    CHECK(to_vector(past.greedy(sigma)) == expected_greedy(src.abs, src.q, sigma));
    CHECK(past.knows(sigma) == !src.abs.abstract_actions(sigma).empty());
    with_actions += !src.abs.abstract_actions(sigma).empty();
  }
  CHECK(past.known_states() == with_actions);
  CHECK(past.statistics().matched_states == src.abs.num_abstract_states());
  CHECK(past.statistics().absent_states == src.abs.num_abstract_states() - with_actions);
  CHECK(past.statistics().dropped_actions == 0);
  CHECK(past.label() == "goal-c14.policy.json (goal=c14)");

  // Saving what was loaded writes the same bytes.
  const fs::path again = file.parent_path() / "again.json";
  save_policy_file(loaded, again);
  CHECK(read_text(again) == read_text(file));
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
    for (const StateEntry& e : r.states)
      for (const ActionValue& a : e.actions) {
        const double original = q(*abs.find_state(e.state), *abs.find_action(a.action));
        CHECK(std::bit_cast<std::uint64_t>(a.q) == std::bit_cast<std::uint64_t>(original));
      }
    const PastPolicy past = PastPolicy::bind(r, abs, "corridor", file);
    CHECK(to_vector(past.greedy(near)).size() == abs.abstract_actions(near).size());
    CHECK(to_vector(past.greedy(far)) == expected_greedy(abs, q, far));
  }
}

TEST_CASE("the empty conjunction: saved, bound, and accepted as a foreign name", "[transfer]") {
  const domain::CompiledTask task = compile_corridor();
  AbstractionSettings s;
  s.left_out_predicates = {"at"};  // leaves nearGoal or nothing
  const Abstraction abs = abstraction::abstract_task(task, s);
  REQUIRE(abs.find_state("⊤"));
  learn::QFunction q(abs.num_abstract_states(), abs.num_abstract_actions());
  q(*abs.find_state("⊤"), *abs.find_action("right")) = 0.5;
  const fs::path file = fresh_dir("empty") / "top.json";
  save_policy_file(make_policy_record(abs, q, "corridor", task.parameters), file);
  REQUIRE(read_text(file).find("\"state\": \"⊤\"") != std::string::npos);
  const PastPolicy past = PastPolicy::load(file, abs, "corridor");
  CHECK(to_vector(past.greedy(*abs.find_state("⊤"))) ==
        std::vector<AbstractActionId>{*abs.find_action("right")});

  // A target (default settings) without ⊤: the name parses over the vocabulary, so it is absent.
  const Abstraction full = abstraction::abstract_task(task);
  REQUIRE_FALSE(full.find_state("⊤"));
  AbstractPolicyRecord r = make_policy_record(
      full, learn::QFunction(full.num_abstract_states(), full.num_abstract_actions()), "corridor",
      {});
  r.states.insert(r.states.begin(), StateEntry{"⊤", {{"right", 1.0}}, {"right"}});
  const PastPolicy bound = PastPolicy::bind(r, full, "corridor", file);
  CHECK(bound.statistics().file_states == full.num_abstract_states() + 1);
  CHECK(bound.statistics().matched_states == full.num_abstract_states());
}

TEST_CASE("a policy bound to another goal of the domain: matched and absent sigmas", "[transfer]") {
  // c14 -> c24: the same S_ab (no predicate says where the goal is), every sigma matched. c31 ->
  // c14: goal c31 is next to the start, so its few sigmas leave most of those of c14 absent.
  const auto [source_goal, target_goal, some_absent] =
      GENERATE(std::make_tuple("c14", "c24", false), std::make_tuple("c31", "c14", true));
  INFO("source goal " << source_goal << ", target goal " << target_goal);
  const KeysDoorsSource source(source_goal);
  const fs::path file = fresh_dir("other-goal") / (std::string(source_goal) + ".json");
  save_policy_file(source.record, file);

  const domain::CompiledTask target_task =
      compile_shipped("keys_doors.rmdp", {{"goal", target_goal}});
  const Abstraction target = abstraction::abstract_task(target_task);
  const PastPolicy past = PastPolicy::load(file, target, target_task.domain_name);
  REQUIRE(past.num_states() == target.num_abstract_states());

  std::map<std::string, const StateEntry*> by_name;
  for (const StateEntry& e : source.record.states) by_name[e.state] = &e;
  std::size_t known = 0, matched = 0, absent_by_name = 0;
  for (AbstractStateId sigma = 0; sigma < target.num_abstract_states(); ++sigma) {
    INFO(target.state_name(sigma));
    const auto it = by_name.find(target.state_name(sigma));
    if (it == by_name.end()) {
      ++absent_by_name;
      CHECK_FALSE(past.knows(sigma));
      CHECK(past.greedy(sigma).empty());
      continue;
    }
    ++matched;
    std::set<std::string> expected(it->second->greedy.begin(), it->second->greedy.end()), got;
    for (const AbstractActionId alpha : past.greedy(sigma)) got.insert(target.action_name(alpha));
    CHECK(got == expected);  // every alpha of keys_doors is an alpha of both tasks
    CHECK(past.knows(sigma) == !expected.empty());
    known += !expected.empty();
  }
  CHECK(past.statistics().file_states == source.abs.num_abstract_states());
  CHECK(past.statistics().matched_states == matched);
  CHECK(past.known_states() == known);
  CHECK(past.statistics().absent_states == target.num_abstract_states() - known);
  CHECK(past.statistics().dropped_actions == 0);
  CHECK(matched > 0);
  CHECK((absent_by_name > 0) == some_absent);
  CHECK(past.label() == std::string(source_goal) + ".json (goal=" + source_goal + ")");
}

TEST_CASE("load_past_policies keeps the order of the files", "[transfer]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path dir = fresh_dir("several");
  AbstractPolicyRecord other = src.record;
  other.task = {{"goal", "c24"}};
  save_policy_file(src.record, dir / "a.json");
  save_policy_file(other, dir / "b.json");
  const std::vector<fs::path> files = {dir / "b.json", dir / "a.json"};
  const std::vector<PastPolicy> past = load_past_policies(files, src.abs, "keys_doors");
  REQUIRE(past.size() == 2);
  CHECK(past[0].label() == "b.json (goal=c24)");
  CHECK(past[1].label() == "a.json (goal=c14)");
  CHECK(past[0].source_task() == other.task);
}

TEST_CASE(
    "greedy alphas that the target does not have are dropped, foreign names must be canonical",
    "[transfer]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path file = fresh_dir("foreign-alpha") / "p.json";
  const AbstractStateId sigma = *src.abs.find_state(src.record.states.front().state);
  REQUIRE(!src.record.states.front().actions.empty());
  const std::string known =
      src.record.states.front().actions.front().action;  // an alpha of the target

  SECTION(
      "a valid alpha over the vocabulary, not an abstract action of the target, tied with a known "
      "one") {
    AbstractPolicyRecord r = src.record;
    r.states.front().actions = {{"move(north)", 1.0}, {known, 1.0}, {"unlock(X)", 0.5}};
    r.states.front().greedy = {"move(north)", known};
    const PastPolicy past = PastPolicy::bind(r, src.abs, "keys_doors", file);
    CHECK(to_vector(past.greedy(sigma)) ==
          std::vector<AbstractActionId>{*src.abs.find_action(known)});
    CHECK(past.statistics().dropped_actions == 1);
  }
  SECTION("a sigma whose only greedy alpha is dropped is absent") {
    AbstractPolicyRecord r = src.record;
    r.states.front().actions = {{"move(north)", 1.0}};
    r.states.front().greedy = {"move(north)"};
    const PastPolicy past = PastPolicy::bind(r, src.abs, "keys_doors", file);
    CHECK_FALSE(past.knows(sigma));
    CHECK(past.statistics().absent_states ==
          PastPolicy::bind(src.record, src.abs, "keys_doors", file).statistics().absent_states + 1);
  }
  SECTION("an alpha not in canonical form") {
    AbstractPolicyRecord r = src.record;
    r.states.front().actions = {{"move(Y)", 1.0}};
    r.states.front().greedy = {"move(Y)"};
    require_policy_error(
        [&] { PastPolicy::bind(r, src.abs, "keys_doors", file); }, file,
        "action \"move(Y)\" is not in canonical form (the abstraction prints it \"move(X)\")");
  }
  SECTION("a sigma not in canonical form") {
    AbstractPolicyRecord r = src.record;
    r.states.front().state = "has(Y) ∧ at(X)";
    require_policy_error([&] { PastPolicy::bind(r, src.abs, "keys_doors", file); }, file,
                         "state \"has(Y) ∧ at(X)\" is not in canonical form");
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
  const auto bind_bad = [&] { PastPolicy::load(bad, src.abs, "keys_doors"); };
  // Edits the file as JSON (keys stay in order), writes it to `bad`.
  const auto edited = [&](auto&& edit) {
    Json j = Json::parse(text);
    edit(j);
    write_text(bad, j.dump(2));
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    std::size_t at = 0, n = 0;
    while ((at = t.find(from, at)) != std::string::npos) {
      t.replace(at, from.size(), to);
      at += to.size();
      ++n;
    }
    REQUIRE(n > 0);
    write_text(bad, t);
  };

  SECTION("another domain") {
    replaced("\"domain\": \"keys_doors\"", "\"domain\": \"blocksworld\"");
    CHECK_NOTHROW(load_bad());
    require_policy_error(
        bind_bad, bad,
        "written for domain \"blocksworld\", the target task is of domain \"keys_doors\"");
  }
  SECTION("other abstraction settings") {
    AbstractionSettings s;
    s.abstracted_types = std::vector<std::string>{"cell", "direction"};
    const Abstraction partial = abstraction::abstract_task(src.task, s);
    require_policy_error(
        [&] { PastPolicy::load(good, partial, "keys_doors"); }, good,
        "written with other abstraction settings (abstracted types all, left-out predicates [], "
        "semantics variant) than the target's (abstracted types [\"cell\", \"direction\"]");
    s = {};
    s.semantics = abstraction::Semantics::core;
    require_policy_error(
        [&] { PastPolicy::load(good, abstraction::abstract_task(src.task, s), "keys_doors"); },
        good, "semantics core)");
  }
  SECTION("the order of listed types does not matter, the substitution is not compared") {
    AbstractionSettings s;
    s.abstracted_types = std::vector<std::string>{"cell", "direction"};
    s.substitution = abstraction::Substitution::injective;
    const Abstraction partial = abstraction::abstract_task(src.task, s);
    const AbstractPolicyRecord r = make_policy_record(
        partial, learn::QFunction(partial.num_abstract_states(), partial.num_abstract_actions()),
        "keys_doors", {});
    AbstractPolicyRecord reordered = r;
    reordered.settings.abstracted_types = std::vector<std::string>{"direction", "cell"};
    reordered.settings.substitution = abstraction::Substitution::plain;
    CHECK(PastPolicy::bind(reordered, partial, "keys_doors", bad).known_states() > 0);
  }
  SECTION("a newer format version") {
    replaced("\"version\": 1,", "\"version\": 2,");
    require_policy_error(load_bad, bad,
                         "format version 2 is newer than this build reads (up to 1)");
  }
  SECTION("a version that is not a positive integer") {
    replaced("\"version\": 1,", "\"version\": 1.0,");
    require_policy_error(load_bad, bad, "\"version\" is not an integer");
    replaced("\"version\": 1,", "\"version\": 0,");
    require_policy_error(load_bad, bad, "format version 0 is not a valid version");
  }
  SECTION("another format") {
    replaced("\"rmdp-abstract-policy\"", "\"rmdp-model\"");
    require_policy_error(load_bad, bad,
                         "not an abstract policy file: \"format\" is \"rmdp-model\"");
  }
  SECTION("an unknown predicate in a sigma") {
    replaced("has(", "holds(");
    require_policy_error(bind_bad, bad, "does not fit the target task: ");
    require_policy_error(bind_bad, bad, "unknown predicate 'holds'");
  }
  SECTION("an unknown predicate in an alpha") {
    replaced("pickup(", "grab(");
    require_policy_error(bind_bad, bad, "action \"grab(X)\" does not fit the target task: ");
    require_policy_error(bind_bad, bad, "unknown predicate 'grab'");
  }
  SECTION("a state predicate used as an action") {
    replaced("\"pickup(X)\"", "\"at(X)\"");
    require_policy_error(bind_bad, bad, "a state predicate, expected an action predicate");
  }
  SECTION("an unknown constant") {
    // Keys stay ground when only cells and directions are abstracted: `has(k2)`.
    AbstractionSettings s;
    s.abstracted_types = std::vector<std::string>{"cell", "direction"};
    const Abstraction partial = abstraction::abstract_task(src.task, s);
    const fs::path file = dir / "partial.json";
    save_policy_file(make_policy_record(partial,
                                        learn::QFunction(partial.num_abstract_states(),
                                                         partial.num_abstract_actions()),
                                        "keys_doors", src.task.parameters),
                     file);
    const std::string partial_text = read_text(file);
    REQUIRE(partial_text.find("k2") != std::string::npos);
    CHECK_NOTHROW(PastPolicy::load(file, partial, "keys_doors"));
    std::string t = partial_text;
    for (std::size_t at = 0; (at = t.find("k2", at)) != std::string::npos;) t.replace(at, 2, "k9");
    write_text(bad, t);
    require_policy_error([&] { PastPolicy::load(bad, partial, "keys_doors"); }, bad,
                         "unknown constant 'k9'");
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
    for (const char* key : {"domain", "task", "abstraction", "states", "version"}) {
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
  broken.format_version = 2;
  require_policy_error([&] { save_policy_file(broken, file); }, file,
                       "format version 2 is not supported");
  CHECK(read_text(file) == before);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);  // no temporary left behind

  CHECK_THROWS_AS(make_policy_record(src.abs, learn::QFunction(1, 1), "keys_doors", {}),
                  std::invalid_argument);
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
  const PastPolicy past = PastPolicy::bind(from_doc, abs, "corridor", example);
  CHECK(to_vector(past.greedy(*abs.find_state("at(X)"))) ==
        std::vector<AbstractActionId>{*abs.find_action("right")});
  // For the record: the file a run writes (copy it into the doc when the format changes).
  UNSCOPED_INFO("produced " << produced);
}

TEST_CASE("linked abstract actions are refused by policy files of format 1, both ways",
          "[transfer][linked]") {
  const KeysDoorsSource& src = keys_doors_source();
  abstraction::AbstractionSettings linked;
  linked.action_variables = abstraction::ActionVariables::linked;
  const abstraction::Abstraction target(src.task.model, src.task.observed, linked);
  const learn::QFunction q_ab(target.num_abstract_states(), target.num_abstract_actions());
  CHECK_THROWS_WITH(transfer::make_policy_record(target, q_ab, "keys_doors", {}),
                    Catch::Contains("linked"));
  CHECK_THROWS_WITH(transfer::PastPolicy::bind(src.record, target, "keys_doors", "fresh.json"),
                    Catch::Contains("fresh.json") && Catch::Contains("linked"));
}
