// Prolog terms as plain values: their kinds, accessors and their rendering as Prolog writes them
// with quoting (writeq): quoted atoms where the text is not a plain atom, escaped quotes.

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmdp/2_front_end/kb/value.hpp"

using rmdp::kb::Solutions;
using rmdp::kb::Value;

TEST_CASE("values render as Prolog's writeq renders the term", "[value]") {
  CHECK(Value().to_string() == "_");
  CHECK(Value::integer(-3).to_string() == "-3");
  CHECK(Value::floating(2.0).to_string() == "2.0");
  CHECK(Value::floating(0.1).to_string() == "0.1");
  CHECK(Value::atom("foo").to_string() == "foo");
  CHECK(Value::atom("c17_b").to_string() == "c17_b");
  CHECK(Value::atom("Foo").to_string() == "'Foo'");
  CHECK(Value::atom("hello world").to_string() == "'hello world'");
  CHECK(Value::atom("it's").to_string() == "'it\\'s'");
  CHECK(Value::atom("").to_string() == "''");
  CHECK(Value::atom("[]").to_string() == "[]");
  CHECK(Value::atom("=<").to_string() == "=<");
  CHECK(Value::atom(",").to_string() == "','");
  CHECK(Value::string("a\"b").to_string() == "\"a\\\"b\"");
  CHECK(Value::string("two\nlines").to_string() == "\"two\\nlines\"");
  const Value term = Value::compound(
      "foo", {Value::atom("bar"), Value::list({Value::integer(1), Value::integer(2)}),
              Value::string("s")});
  CHECK(term.to_string() == "foo(bar, [1, 2], \"s\")");
  CHECK(Value::compound("Odd name", {Value::atom("x")}).to_string() == "'Odd name'(x)");
  CHECK(Value::list({}).to_string() == "[]");
}

TEST_CASE("a value's accessors answer for its kind and refuse the others", "[value]") {
  const Value i = Value::integer(42);
  CHECK(i.kind() == Value::Kind::integer);
  CHECK(i.as_integer() == 42);
  CHECK_THROWS_AS(i.as_floating(), std::logic_error);
  CHECK_THROWS_AS(i.name(), std::logic_error);
  const Value f = Value::floating(1.5);
  CHECK(f.as_floating() == 1.5);
  CHECK_THROWS_AS(f.as_integer(), std::logic_error);
  const Value c = Value::compound("at", {Value::atom("c1"), Value::integer(3)});
  CHECK(c.kind() == Value::Kind::compound);
  CHECK(c.name() == "at");
  REQUIRE(c.arity() == 2);
  CHECK(c.args()[0] == Value::atom("c1"));
  CHECK(c.args()[1] == Value::integer(3));
  CHECK(Value().is_variable());
  CHECK_FALSE(c.is_variable());
}

TEST_CASE("values are equal only when kind and content are", "[value]") {
  CHECK(Value::atom("a") == Value::atom("a"));
  CHECK_FALSE(Value::atom("a") == Value::string("a"));
  CHECK_FALSE(Value::integer(1) == Value::floating(1.0));
  CHECK_FALSE(Value::list({Value::atom("a")}) == Value::compound("a", {}));
  CHECK(Value::list({Value::integer(1)}) == Value::list({Value::integer(1)}));
  CHECK_FALSE(Value::list({Value::integer(1)}) == Value::list({Value::integer(2)}));
}

TEST_CASE("solutions are read by row and variable name", "[value]") {
  Solutions s;
  s.variables = {"X", "Y"};
  s.rows = {{Value::atom("a"), Value::integer(1)}, {Value::atom("b"), Value::integer(2)}};
  CHECK(s.size() == 2);
  CHECK_FALSE(s.empty());
  CHECK(s.at(1, "X") == Value::atom("b"));
  CHECK(s.at(0, "Y") == Value::integer(1));
  CHECK_THROWS_AS(s.at(0, "Z"), std::out_of_range);
  CHECK_THROWS_AS(s.at(2, "X"), std::out_of_range);
  CHECK(Solutions{}.empty());
}
