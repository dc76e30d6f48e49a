// DomainError: the place, the message, and the source line with a caret when it can be read; and
// load_domain, which reports a semantic error that way.

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "support/domain_text.hpp"

using namespace rmdp;
using rmdp::test::corridor_with;

TEST_CASE("the full message has the file, the source line and a caret", "[domain]") {
  const auto path =
      test::write_domain("checker-caret", corridor_with("fluent at(cell);", "fluent at(cel);"));
  try {
    domain::load_domain(path.string());
    FAIL("no error");
  } catch (const domain::DomainError& e) {
    CHECK(std::string(e.what()) ==
          path.string() + ":4:11: error: unknown type 'cel'\n  fluent at(cel);\n            ^");
  }
}

TEST_CASE("a DomainError reads its source excerpt from regular files only", "[domain][limits]") {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rmdp-test-render-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "fifo.rmdp";
  std::filesystem::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);  // nobody writes: reading it would block
  const domain::DomainError e({fifo.string(), 1, 1}, "m");
  CHECK(std::string(e.what()) == fifo.string() + ":1:1: error: m");
  const auto nul = test::write_domain("render-nul", std::string("type a\0b;\n", 10));
  const domain::DomainError f({nul.string(), 1, 6}, "m");
  CHECK(std::string(f.what()) == nul.string() + ":1:6: error: m\n  type a?b;\n       ^");
  std::filesystem::remove_all(dir);
}
