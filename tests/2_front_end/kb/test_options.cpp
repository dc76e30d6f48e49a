// The engine's limits: every setting out of its range is refused, naming the setting.

#include <catch2/catch.hpp>
#include <chrono>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "rmdp/2_front_end/kb/options.hpp"

using namespace rmdp::kb;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

TEST_CASE("invalid engine limits are refused, naming the setting", "[options]") {
  EngineOptions good;
  CHECK_NOTHROW(validate(good));
  EngineOptions bad = good;
  bad.time_limit = 0ms;
  CHECK_THROWS_WITH(validate(bad), Contains("time_limit must be a positive number of seconds"));
  bad.time_limit = -5ms;
  CHECK_THROWS_AS(validate(bad), std::invalid_argument);
  bad.time_limit = kMaxTimeLimit + 1ms;
  CHECK_THROWS_WITH(validate(bad), Contains("at most 86400 s"));
  bad = good;
  bad.stack_limit_bytes = 0;
  CHECK_THROWS_WITH(validate(bad), Contains("stack_limit must be at least 1 MB"));
  bad.stack_limit_bytes = std::numeric_limits<std::size_t>::max();
  CHECK_THROWS_WITH(validate(bad), Contains("at most the physical memory"));
  bad = good;
  bad.unresponsive_after = 0ms;
  CHECK_THROWS_WITH(validate(bad), Contains("unresponsive_after must be"));
}

TEST_CASE("query limits: 0 turns the time limit off, out-of-range values are refused",
          "[options]") {
  QueryOptions off;
  off.time_limit = 0ms;
  CHECK_NOTHROW(validate(off));
  QueryOptions negative;
  negative.time_limit = -1ms;
  CHECK_THROWS_AS(validate(negative), std::invalid_argument);
  QueryOptions huge;
  huge.time_limit = kMaxTimeLimit * 2;
  CHECK_THROWS_AS(validate(huge), std::invalid_argument);
  QueryOptions no_stack;
  no_stack.stack_limit_bytes = 0;
  CHECK_THROWS_AS(validate(no_stack), std::invalid_argument);
}
