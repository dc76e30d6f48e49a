// Tests for rmdp::kb::PreparedQuery: a goal parsed once, run with parameters (Catch2 2.13).
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"

using namespace rmdp::kb;

namespace {

Engine& engine() {
  return Engine::instance();
}

}  // namespace

TEST_CASE("prepared queries with parameters", "[engine]") {
  Engine& e = engine();
  e.consult("kb_prep",
            "edge(a,b). edge(b,c). edge(c,d).\npath(X,Y) :- edge(X,Y).\npath(X,Y) :- edge(X,Z), "
            "path(Z,Y).\n",
            "prep.pl");
  PreparedQuery q = e.prepare("kb_prep", "path(From, To)", {"From"});
  CHECK(q.variables() == std::vector<std::string>{"To"});
  const Value from_a[] = {Value::atom("a")};
  CHECK(q.all(from_a).size() == 3);
  const Value from_c[] = {Value::atom("c")};
  Solutions s = q.all(from_c);
  REQUIRE(s.size() == 1);
  CHECK(s.at(0, "To") == Value::atom("d"));
  CHECK_THROWS_AS(q.all(), std::invalid_argument);
  CHECK_THROWS_AS(e.prepare("kb_prep", "path(X, Y)", {"Nope"}), QueryError);
}
