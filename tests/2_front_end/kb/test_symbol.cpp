// Constants of the fast state path: a symbol or a 64-bit integer, compared by kind and content.

#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>

#include "rmdp/2_front_end/kb/engine.hpp"
#include "rmdp/2_front_end/kb/symbol.hpp"

using namespace rmdp::kb;

namespace {

Engine& engine() {
  return Engine::instance();
}

}  // namespace

TEST_CASE("a constant is a symbol or an integer, never both", "[symbol]") {
  const Constant n = Constant::integer(-7);
  CHECK(n.is_integer());
  CHECK_FALSE(n.is_symbol());
  CHECK(n.as_integer() == -7);
  CHECK(n.symbol() == Symbol());
  const std::int64_t low = std::numeric_limits<std::int64_t>::min();
  CHECK(Constant::integer(low).as_integer() == low);

  const Symbol goal = engine().symbol("goal");
  const Constant s(goal);
  CHECK(s.is_symbol());
  CHECK_FALSE(s.is_integer());
  CHECK(s.symbol() == goal);
  // Same bits, other kind: an integer equal to a symbol's handle is not that symbol.
  CHECK_FALSE(Constant::integer(static_cast<std::int64_t>(goal.handle())) == s);
}

TEST_CASE("symbols are interned: one name, one symbol", "[symbol]") {
  const Symbol a = engine().symbol("c17");
  CHECK(engine().symbol("c17") == a);
  CHECK_FALSE(engine().symbol("c18") == a);
  CHECK(std::hash<Symbol>{}(a) == std::hash<Symbol>{}(engine().symbol("c17")));
  CHECK(engine().name(a) == "c17");
}

TEST_CASE("a ground atom renders as name(argument, argument)", "[symbol]") {
  Engine& e = engine();
  const GroundAtom at{e.symbol("at"), {Constant(e.symbol("c17"))}};
  CHECK(e.to_string(at) == "at(c17)");
  const GroundAtom pos{e.symbol("pos"), {Constant::integer(3), Constant::integer(-4)}};
  CHECK(e.to_string(pos) == "pos(3, -4)");
  CHECK(at == GroundAtom{e.symbol("at"), {Constant(e.symbol("c17"))}});
  CHECK_FALSE(at == GroundAtom{e.symbol("at"), {Constant(e.symbol("c18"))}});
}
