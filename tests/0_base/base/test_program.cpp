// External programs run without a shell, their output and messages captured.

#include <catch2/catch.hpp>

#include <string>

#include "rmdp/0_base/base/program.hpp"

using rmdp::run_program;

TEST_CASE("programs run without a shell and their output is captured", "[program]") {
  const auto echoed = run_program({"printf", "%s|", "a b", "$HOME;"});
  REQUIRE(echoed);
  CHECK(echoed->status == 0);
  CHECK(echoed->output == "a b|$HOME;|");
  const auto failed = run_program({"false"});
  REQUIRE(failed);
  CHECK(failed->status == 1);
  const auto complained = run_program({"ls", "/rmdp-no-such-folder"});
  REQUIRE(complained);
  CHECK(complained->status != 0);
  CHECK(complained->output.empty());
  CHECK(complained->messages.find("rmdp-no-such-folder") != std::string::npos);
  CHECK(!run_program({"rmdp-no-such-program"}));
}
