// Binding policy records to target tasks: the greedy sets on the source task itself, transfer to
// another task of the domain, names the target does not have, and records that do not fit.

#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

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

TEST_CASE("a record bound to its own task gives the greedy sets of Q_ab", "[transfer][bind]") {
  const KeysDoorsSource& src = keys_doors_source();
  const BoundPastPolicy bound =
      bind_past_policy(src.record, src.abs, src.task.domain_name, "dir/goal-c14.policy.json");
  const agents::PastPolicy& past = bound.policy;
  REQUIRE(past.num_states() == src.abs.num_abstract_states());
  std::size_t with_actions = 0;
  for (AbstractStateId sigma = 0; sigma < src.abs.num_abstract_states(); ++sigma) {
    INFO(src.abs.state_name(sigma));
    CHECK(to_vector(past.greedy(sigma)) == expected_greedy(src.abs, src.q, sigma));
    CHECK(past.knows(sigma) == !src.abs.abstract_actions(sigma).empty());
    with_actions += !src.abs.abstract_actions(sigma).empty();
  }
  CHECK(past.known_states() == with_actions);
  CHECK(bound.statistics.file_states == src.abs.num_abstract_states());
  CHECK(bound.statistics.matched_states == src.abs.num_abstract_states());
  CHECK(bound.statistics.known_states == with_actions);
  CHECK(bound.statistics.absent_states == src.abs.num_abstract_states() - with_actions);
  CHECK(bound.statistics.dropped_actions == 0);
  CHECK(past.label() == "goal-c14.policy.json (goal=c14)");
  CHECK(past.source_task() == src.task.parameters);
}

TEST_CASE("the empty conjunction: saved, bound, and accepted as a foreign name",
          "[transfer][bind]") {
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
  const agents::PastPolicy past = load_past_policy(file, abs, "corridor").policy;
  CHECK(to_vector(past.greedy(*abs.find_state("⊤"))) ==
        std::vector<AbstractActionId>{*abs.find_action("right")});

  // A target (default settings) without ⊤: the name parses over the vocabulary, so it is absent.
  const Abstraction full = abstraction::abstract_task(task);
  REQUIRE_FALSE(full.find_state("⊤"));
  AbstractPolicyRecord r = make_policy_record(
      full, learn::QFunction(full.num_abstract_states(), full.num_abstract_actions()), "corridor",
      {});
  r.states.insert(r.states.begin(), StateEntry{"⊤", {{"right", 1.0}}, {"right"}});
  const BindStatistics statistics = bind_past_policy(r, full, "corridor", file).statistics;
  CHECK(statistics.file_states == full.num_abstract_states() + 1);
  CHECK(statistics.matched_states == full.num_abstract_states());
}

TEST_CASE("a policy bound to another goal of the domain: matched and absent sigmas",
          "[transfer][bind]") {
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
  const BoundPastPolicy bound = load_past_policy(file, target, target_task.domain_name);
  const agents::PastPolicy& past = bound.policy;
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
  CHECK(bound.statistics.file_states == source.abs.num_abstract_states());
  CHECK(bound.statistics.matched_states == matched);
  CHECK(past.known_states() == known);
  CHECK(bound.statistics.known_states == known);
  CHECK(bound.statistics.absent_states == target.num_abstract_states() - known);
  CHECK(bound.statistics.dropped_actions == 0);
  CHECK(matched > 0);
  CHECK((absent_by_name > 0) == some_absent);
  CHECK(past.label() == std::string(source_goal) + ".json (goal=" + source_goal + ")");
}

TEST_CASE("load_past_policies keeps the order of the files", "[transfer][bind]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path dir = fresh_dir("several");
  AbstractPolicyRecord other = src.record;
  other.task = {{"goal", "c24"}};
  save_policy_file(src.record, dir / "a.json");
  save_policy_file(other, dir / "b.json");
  const std::vector<fs::path> files = {dir / "b.json", dir / "a.json"};
  const std::vector<agents::PastPolicy> past = load_past_policies(files, src.abs, "keys_doors");
  REQUIRE(past.size() == 2);
  CHECK(past[0].label() == "b.json (goal=c24)");
  CHECK(past[1].label() == "a.json (goal=c14)");
  CHECK(past[0].source_task() == other.task);
}

TEST_CASE(
    "greedy alphas that the target does not have are dropped, foreign names must be canonical",
    "[transfer][bind]") {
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
    const BoundPastPolicy bound = bind_past_policy(r, src.abs, "keys_doors", file);
    CHECK(to_vector(bound.policy.greedy(sigma)) ==
          std::vector<AbstractActionId>{*src.abs.find_action(known)});
    CHECK(bound.statistics.dropped_actions == 1);
  }
  SECTION("a sigma whose only greedy alpha is dropped is absent") {
    AbstractPolicyRecord r = src.record;
    r.states.front().actions = {{"move(north)", 1.0}};
    r.states.front().greedy = {"move(north)"};
    const BoundPastPolicy bound = bind_past_policy(r, src.abs, "keys_doors", file);
    CHECK_FALSE(bound.policy.knows(sigma));
    CHECK(bound.statistics.absent_states ==
          bind_past_policy(src.record, src.abs, "keys_doors", file).statistics.absent_states + 1);
  }
  SECTION("an alpha not in canonical form") {
    AbstractPolicyRecord r = src.record;
    r.states.front().actions = {{"move(Y)", 1.0}};
    r.states.front().greedy = {"move(Y)"};
    require_policy_error(
        [&] { bind_past_policy(r, src.abs, "keys_doors", file); }, file,
        "action \"move(Y)\" is not in canonical form (the abstraction prints it \"move(X)\")");
  }
  SECTION("a sigma not in canonical form") {
    AbstractPolicyRecord r = src.record;
    r.states.front().state = "has(Y) ∧ at(X)";
    require_policy_error([&] { bind_past_policy(r, src.abs, "keys_doors", file); }, file,
                         "state \"has(Y) ∧ at(X)\" is not in canonical form");
  }
  SECTION("an invalid record is refused before it is matched") {
    AbstractPolicyRecord r = src.record;
    r.domain.clear();
    require_policy_error([&] { bind_past_policy(r, src.abs, "keys_doors", file); }, file,
                         "the domain name is empty");
  }
}

TEST_CASE("policy files that do not fit the target task are refused with the reason",
          "[transfer][bind][errors]") {
  const KeysDoorsSource& src = keys_doors_source();
  const fs::path dir = fresh_dir("misfit");
  const fs::path good = dir / "good.json";
  save_policy_file(src.record, good);
  const std::string text = read_text(good);
  const fs::path bad = dir / "bad.json";
  const auto bind_bad = [&] { load_past_policy(bad, src.abs, "keys_doors"); };

  SECTION("another domain") {
    write_replaced(bad, text, "\"domain\": \"keys_doors\"", "\"domain\": \"blocksworld\"");
    CHECK_NOTHROW(load_policy_file(bad));
    require_policy_error(
        bind_bad, bad,
        "written for domain \"blocksworld\", the target task is of domain \"keys_doors\"");
  }
  SECTION("other abstraction settings") {
    AbstractionSettings s;
    s.abstracted_types = std::vector<std::string>{"cell", "direction"};
    const Abstraction partial = abstraction::abstract_task(src.task, s);
    require_policy_error(
        [&] { load_past_policy(good, partial, "keys_doors"); }, good,
        "written with other abstraction settings (abstracted types all, left-out predicates [], "
        "semantics variant) than the target's (abstracted types [\"cell\", \"direction\"]");
    s = {};
    s.semantics = abstraction::Semantics::core;
    require_policy_error(
        [&] { load_past_policy(good, abstraction::abstract_task(src.task, s), "keys_doors"); },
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
    CHECK(bind_past_policy(reordered, partial, "keys_doors", bad).policy.known_states() > 0);
  }
  SECTION("an unknown predicate in a sigma") {
    write_replaced(bad, text, "has(", "holds(");
    require_policy_error(bind_bad, bad, "does not fit the target task: ");
    require_policy_error(bind_bad, bad, "unknown predicate 'holds'");
  }
  SECTION("an unknown predicate in an alpha") {
    write_replaced(bad, text, "pickup(", "grab(");
    require_policy_error(bind_bad, bad, "action \"grab(X)\" does not fit the target task: ");
    require_policy_error(bind_bad, bad, "unknown predicate 'grab'");
  }
  SECTION("a state predicate used as an action") {
    write_replaced(bad, text, "\"pickup(X)\"", "\"at(X)\"");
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
    CHECK_NOTHROW(load_past_policy(file, partial, "keys_doors"));
    write_replaced(bad, partial_text, "k2", "k9");
    require_policy_error([&] { load_past_policy(bad, partial, "keys_doors"); }, bad,
                         "unknown constant 'k9'");
  }
  SECTION("a target with linked abstract actions; the message names the setting, not a flag") {
    AbstractionSettings linked;
    linked.action_variables = abstraction::ActionVariables::linked;
    const Abstraction target(src.task.model, src.task.observed, linked);
    require_policy_error([&] { bind_past_policy(src.record, target, "keys_doors", "fresh.json"); },
                         "fresh.json",
                         "the target task uses linked abstract actions "
                         "(AbstractionSettings::action_variables = linked); policy files of "
                         "format versions 1 and 2 hold fresh-variable abstract actions only");
  }
}
