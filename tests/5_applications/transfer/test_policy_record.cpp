// Policy records: what make_policy_record takes from an abstraction and its Q_ab, and the
// invariants validate_policy_record enforces on every record read or written.

#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy_fixtures.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"

using namespace rmdp;
using namespace rmdp::transfer;
using namespace rmdp::test;
using abstraction::AbstractActionId;
using abstraction::AbstractStateId;

TEST_CASE("make_policy_record lists every sigma in id order with its values and its argmax set",
          "[transfer][record]") {
  const KeysDoorsSource& src = keys_doors_source();
  const AbstractPolicyRecord& r = src.record;
  CHECK(r.format_version == policy_file_version);
  CHECK(r.domain == "keys_doors");
  CHECK(r.task == src.task.parameters);
  CHECK(r.settings.abstracted_types == src.abs.settings().abstracted_types);
  CHECK(r.settings.semantics == src.abs.settings().semantics);
  REQUIRE(r.states.size() == src.abs.num_abstract_states());
  std::size_t without_actions = 0;
  for (AbstractStateId sigma = 0; sigma < src.abs.num_abstract_states(); ++sigma) {
    const StateEntry& e = r.states[sigma];
    INFO(e.state);
    CHECK(e.state == src.abs.state_name(sigma));
    const auto alphas = src.abs.abstract_actions(sigma);
    REQUIRE(e.actions.size() == alphas.size());
    for (std::size_t k = 0; k < alphas.size(); ++k) {
      CHECK(e.actions[k].action == src.abs.action_name(alphas[k]));
      CHECK(e.actions[k].q == src.q(sigma, alphas[k]));
    }
    std::vector<std::string> expected;
    for (const AbstractActionId alpha : expected_greedy(src.abs, src.q, sigma))
      expected.push_back(src.abs.action_name(alpha));
    CHECK(e.greedy == expected);
    without_actions += alphas.empty();
  }
  CHECK(without_actions < r.states.size());
  CHECK_NOTHROW(validate_policy_record(r, "made.json"));
}

TEST_CASE("make_policy_record refuses a Q_ab of another shape and linked abstract actions",
          "[transfer][record]") {
  const KeysDoorsSource& src = keys_doors_source();
  CHECK_THROWS_AS(make_policy_record(src.abs, learn::QFunction(1, 1), "keys_doors", {}),
                  std::invalid_argument);
  abstraction::AbstractionSettings linked;
  linked.action_variables = abstraction::ActionVariables::linked;
  const abstraction::Abstraction target(src.task.model, src.task.observed, linked);
  const learn::QFunction q_ab(target.num_abstract_states(), target.num_abstract_actions());
  CHECK_THROWS_WITH(make_policy_record(target, q_ab, "keys_doors", {}), Catch::Contains("linked"));
}

TEST_CASE("validate_policy_record names the file and the first broken invariant",
          "[transfer][record][errors]") {
  const KeysDoorsSource& src = keys_doors_source();
  AbstractPolicyRecord r = src.record;
  std::size_t two = 0;  // a sigma with two actions
  while (two < r.states.size() && r.states[two].actions.size() < 2) ++two;
  REQUIRE(two < r.states.size());
  StateEntry& e = r.states[two];
  const std::string where = "states[" + std::to_string(two) + "] (state \"" + e.state + "\")";
  const auto broken = [&](const std::string& reason) {
    require_policy_error([&] { validate_policy_record(r, "r.json"); }, "r.json", reason);
  };

  SECTION("an unsupported version") {
    r.format_version = 0;
    broken("format version 0 is not supported (this build reads 1 to 2)");
    r.format_version = 3;
    broken("format version 3 is not supported");
  }
  SECTION("an empty domain") {
    r.domain.clear();
    broken("the domain name is empty");
  }
  SECTION("a task parameter given twice or unnamed") {
    r.task = {{"goal", "c14"}, {"goal", "c24"}};
    broken("task parameter \"goal\" is empty or given twice");
    r.task = {{"", "c14"}};
    broken("task parameter \"\" is empty or given twice");
  }
  SECTION("an unnamed or duplicate sigma") {
    r.states.push_back(r.states.front());
    broken("duplicate state \"" + r.states.front().state + "\" at states[" +
           std::to_string(r.states.size() - 1) + "]");
    r.states.back().state.clear();
    broken("states[" + std::to_string(r.states.size() - 1) + "] has an empty state name");
  }
  SECTION("an unnamed, duplicate or non-finite alpha") {
    e.actions.push_back(e.actions.front());
    broken(where + " lists action \"" + e.actions.front().action + "\" twice");
    e.actions.back().action.clear();
    broken(where + " has an action with an empty name");
    e.actions.pop_back();
    e.actions.front().q = std::numeric_limits<double>::infinity();
    broken(where + ": the q of action \"" + e.actions.front().action + "\" is not finite");
  }
  SECTION("a greedy set that is not the argmax set of the actions") {
    e.greedy = {"unlock(Z)"};
    broken(where + ": greedy action \"unlock(Z)\" is not among its actions");
    e.actions[0].q = 1.0;
    e.actions[1].q = 1.0;
    e.greedy = {e.actions[0].action, e.actions[0].action};
    broken(where + ": greedy action \"" + e.actions[0].action + "\" is given twice");
    e.greedy = {e.actions[0].action};
    broken("is not the set of its actions with the maximal q");
    e.greedy = {e.actions[1].action, e.actions[0].action};  // order does not matter
    for (std::size_t k = 2; k < e.actions.size(); ++k) e.actions[k].q = 0.0;
    CHECK_NOTHROW(validate_policy_record(r, "r.json"));
  }
}
