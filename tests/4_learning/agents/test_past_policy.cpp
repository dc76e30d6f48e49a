// PastPolicy: the learner's view of a past abstract policy, built from its greedy sets.

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/4_learning/agents/past_policy.hpp"

using rmdp::abstraction::AbstractActionId;
using rmdp::agents::PastPolicy;

namespace {

std::vector<AbstractActionId> greedy_of(const PastPolicy& p, rmdp::abstraction::AbstractStateId s) {
  const auto span = p.greedy(s);
  return {span.begin(), span.end()};
}

}  // namespace

TEST_CASE("PastPolicy keeps each greedy set in increasing order, an empty set is unknown",
          "[agents][past_policy]") {
  const std::vector<std::vector<AbstractActionId>> greedy = {{3, 1}, {}, {0}, {2, 4, 0}};
  const PastPolicy p("p.json (goal=c14)", greedy, 5, {{"goal", "c14"}});
  REQUIRE(p.num_states() == 4);
  CHECK(greedy_of(p, 0) == std::vector<AbstractActionId>{1, 3});
  CHECK(greedy_of(p, 1).empty());
  CHECK(greedy_of(p, 2) == std::vector<AbstractActionId>{0});
  CHECK(greedy_of(p, 3) == std::vector<AbstractActionId>{0, 2, 4});
  CHECK(p.knows(0));
  CHECK_FALSE(p.knows(1));
  CHECK(p.knows(2));
  CHECK(p.known_states() == 3);
  CHECK(p.label() == "p.json (goal=c14)");
  CHECK(p.source_task() == std::vector<std::pair<std::string, std::string>>{{"goal", "c14"}});
}

TEST_CASE("PastPolicy without sigmas or without a source task", "[agents][past_policy]") {
  const PastPolicy none("none", {}, 3);
  CHECK(none.num_states() == 0);
  CHECK(none.known_states() == 0);
  CHECK(none.source_task().empty());
  const PastPolicy unknown("unknown", {{}, {}}, 3);
  CHECK(unknown.num_states() == 2);
  CHECK(unknown.known_states() == 0);
  CHECK_FALSE(unknown.knows(0));
  CHECK_FALSE(unknown.knows(1));
}

TEST_CASE("PastPolicy refuses an abstract action id the task does not have",
          "[agents][past_policy]") {
  CHECK_THROWS_MATCHES(PastPolicy("bad", {{0}, {1, 2}}, 2), std::invalid_argument,
                       Catch::Message("PastPolicy bad: abstract action id 2 out of range (the task "
                                      "has 2)"));
  CHECK_NOTHROW(PastPolicy("fits", {{0}, {1}}, 2));
}
