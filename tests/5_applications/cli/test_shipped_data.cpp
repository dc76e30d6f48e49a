// The shipped data's short names: a FILE argument that names nothing in the working directory is
// looked up among the shipped domains (experiment files), and the error lists them.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "shipped_data.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace rmdp::cli;

namespace {

void touch(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "x\n";
}

/// A data folder like <prefix>/share/rmdp and an empty working directory, both removed at the end;
/// the test runs in the working directory.
struct Fixture {
  fs::path root = fs::temp_directory_path() / ("rmdp-test-shipped-" + std::to_string(::getpid()));
  fs::path data = root / "share" / "rmdp";
  fs::path work = root / "work";
  fs::path previous = fs::current_path();

  Fixture() {
    fs::remove_all(root);
    touch(data / "domains" / "navigation.rmdp");
    touch(data / "domains" / "navigation.map");
    touch(data / "domains" / "blocksworld.rmdp");
    fs::create_directories(data / "domains" / "folder.rmdp");  // not a file: no name
    touch(data / "examples" / "navigation" / "navigation.toml");
    touch(data / "examples" / "navigation" / "figure1.gp");
    touch(data / "examples" / "other" / "sweep.toml");
    fs::create_directories(work);
    fs::current_path(work);
  }
  ~Fixture() {
    fs::current_path(previous);
    fs::remove_all(root);
  }
};

std::string message_of(const std::string& what, const std::string& path, ShippedKind kind,
                       const std::optional<fs::path>& data) {
  return rmdp::test::expect_throw<rmdp::Error>(
             [&] { require_shipped_or_existing(what, path, kind, data); })
      .what();
}

}  // namespace

TEST_CASE("shipped_names lists the shipped files of a kind by stem, sorted", "[cli][shipped]") {
  const Fixture f;
  CHECK(shipped_names(f.data, ShippedKind::domain) ==
        std::vector<std::string>{"blocksworld", "navigation"});
  CHECK(shipped_names(f.data, ShippedKind::experiment) ==
        std::vector<std::string>{"navigation", "sweep"});
  CHECK(shipped_names(f.root / "none", ShippedKind::domain).empty());
}

TEST_CASE("resolve_shipped maps a short name to the shipped file", "[cli][shipped]") {
  const Fixture f;
  const std::string navigation = (f.data / "domains" / "navigation.rmdp").string();
  CHECK(resolve_shipped("navigation", ShippedKind::domain, f.data) == navigation);
  CHECK(resolve_shipped("navigation.rmdp", ShippedKind::domain, f.data) == navigation);
  CHECK(resolve_shipped("navigation", ShippedKind::experiment, f.data) ==
        (f.data / "examples" / "navigation" / "navigation.toml").string());
  CHECK(resolve_shipped("sweep.toml", ShippedKind::experiment, f.data) ==
        (f.data / "examples" / "other" / "sweep.toml").string());
}

TEST_CASE("resolve_shipped leaves every other argument as it is", "[cli][shipped]") {
  const Fixture f;
  // Unknown names, other extensions, names with a folder part, special names.
  for (const char* argument : {"navigaton", "navigation.map", "navigation.toml", "folder",
                               "./navigation", "sub/navigation", "/navigation", ".", "..", ""})
    CHECK(resolve_shipped(argument, ShippedKind::domain, f.data) == argument);
  CHECK(resolve_shipped("navigation.rmdp", ShippedKind::experiment, f.data) == "navigation.rmdp");
  // Without a data folder nothing is looked up.
  CHECK(resolve_shipped("navigation", ShippedKind::domain, std::nullopt) == "navigation");
  // A file of that name in the working directory wins; a folder does not, since it can be no
  // domain file, unless no shipped file has the name.
  touch(f.work / "navigation");
  CHECK(resolve_shipped("navigation", ShippedKind::domain, f.data) == "navigation");
  fs::create_directories(f.work / "navigation.rmdp");
  CHECK(resolve_shipped("navigation.rmdp", ShippedKind::domain, f.data) ==
        (f.data / "domains" / "navigation.rmdp").string());
  fs::create_directories(f.work / "sweep");
  CHECK(resolve_shipped("sweep", ShippedKind::experiment, f.data) ==
        (f.data / "examples" / "other" / "sweep.toml").string());
  CHECK(resolve_shipped("sweep", ShippedKind::domain, f.data) == "sweep");
}

TEST_CASE("require_shipped_or_existing names the argument and lists the shipped names",
          "[cli][shipped]") {
  const Fixture f;
  const std::string work = fs::current_path().string();
  CHECK(message_of("FILE", "navigaton", ShippedKind::domain, f.data) ==
        "FILE \"navigaton\": no such file (resolved to " + work +
            "/navigaton), nor a domain shipped with rmdp (blocksworld, navigation)");
  CHECK(message_of("EXPERIMENT", "x.toml", ShippedKind::experiment, f.data) ==
        "EXPERIMENT \"x.toml\": no such file (resolved to " + work +
            "/x.toml), nor an experiment shipped with rmdp (navigation, sweep)");
  // A path with a folder part is no short name: the names are not listed.
  CHECK(message_of("FILE", "sub/x.rmdp", ShippedKind::domain, f.data) ==
        "FILE \"sub/x.rmdp\": no such file (resolved to " + work + "/sub/x.rmdp)");
  CHECK(message_of("FILE", "x", ShippedKind::domain, std::nullopt) ==
        "FILE \"x\": no such file (resolved to " + work +
            "/x), and the data shipped with rmdp were not found beside the program");
  CHECK(message_of("FILE", "x", ShippedKind::domain, f.root / "work") ==
        "FILE \"x\": no such file (resolved to " + work + "/x), and no domain is shipped in " +
            (f.root / "work").string());
  // What exists is left to the readers, whose messages say what is wrong with it.
  touch(f.work / "present.rmdp");
  fs::create_directories(f.work / "folder");
  CHECK_NOTHROW(require_shipped_or_existing("FILE", "present.rmdp", ShippedKind::domain, f.data));
  CHECK_NOTHROW(require_shipped_or_existing("FILE", "folder", ShippedKind::domain, f.data));
  CHECK_NOTHROW(require_shipped_or_existing(
      "FILE", (f.data / "domains" / "navigation.rmdp").string(), ShippedKind::domain, f.data));
}
