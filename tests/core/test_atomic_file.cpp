// write_file_atomically: the target appears complete or not at all, and no temporary remains.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmdp/core/atomic_file.hpp"
#include "rmdp/core/error.hpp"

namespace fs = std::filesystem;
using rmdp::core::write_file_atomically;

namespace {

struct TemporaryFolder {
  fs::path path;
  TemporaryFolder() {
    path = fs::temp_directory_path() / ("rmdp-test-cli-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("write_file_atomically writes and replaces a file", "[core][file]") {
  TemporaryFolder dir;
  const fs::path target = dir.path / "model.json";
  write_file_atomically(target, [](std::ostream& out) { out << "first"; });
  CHECK(read(target) == "first");
  write_file_atomically(target, [](std::ostream& out) { out << "second"; });
  CHECK(read(target) == "second");
  CHECK(dir.entries() == 1);
}

TEST_CASE("write_file_atomically leaves the target untouched when writing fails", "[core][file]") {
  TemporaryFolder dir;
  const fs::path target = dir.path / "model.json";
  write_file_atomically(target, [](std::ostream& out) { out << "old"; });

  SECTION("the writer throws") {
    CHECK_THROWS_WITH(write_file_atomically(target,
                                            [](std::ostream& out) {
                                              out << "partial";
                                              throw std::runtime_error("boom");
                                            }),
                      "boom");
  }
  SECTION("the stream fails") {
    CHECK_THROWS_AS(write_file_atomically(target,
                                          [](std::ostream& out) {
                                            out << "partial";
                                            out.setstate(std::ios::badbit);
                                          }),
                    rmdp::Error);
  }
  CHECK(read(target) == "old");
  CHECK(dir.entries() == 1);  // no temporary left
}

TEST_CASE("write_file_atomically fails cleanly in a missing folder or onto a folder",
          "[core][file]") {
  TemporaryFolder dir;
  const fs::path missing = dir.path / "no-such-dir" / "model.json";
  try {
    write_file_atomically(missing, [](std::ostream& out) { out << "x"; });
    FAIL("no exception");
  } catch (const rmdp::Error& e) {
    const std::string message = e.what();
    CHECK(message.starts_with("cannot write \"" + missing.string() + "\": cannot create \""));
    CHECK(message.ends_with(": No such file or directory"));
  }
  CHECK_FALSE(fs::exists(missing));

  fs::create_directory(dir.path / "sub");
  CHECK_THROWS_AS(write_file_atomically(dir.path / "sub", [](std::ostream& out) { out << "x"; }),
                  rmdp::Error);
  CHECK(fs::is_directory(dir.path / "sub"));
  CHECK(dir.entries() == 1);
}
