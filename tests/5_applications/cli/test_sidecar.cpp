// read_sidecar: the discount and horizon of a PPDDL domain from a small TOML file, and every
// problem with it named by --sidecar, the file, the line and the column.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "sidecar.hpp"

using namespace rmdp;

namespace {

std::filesystem::path sidecar_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "rmdp-test-sidecar";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::filesystem::path& path) {
  try {
    (void)cli::read_sidecar(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("a sidecar gives the discount and the horizon, each optional", "[sidecar]") {
  const cli::Sidecar both =
      cli::read_sidecar(sidecar_file("both.toml", "# a comment\ndiscount = 0.9\nhorizon = 40\n"));
  CHECK(both.discount == 0.9);
  CHECK(both.horizon == std::size_t{40});
  const cli::Sidecar none = cli::read_sidecar(sidecar_file("none.toml", ""));
  CHECK_FALSE(none.discount);
  CHECK_FALSE(none.horizon);
  // An integer discount is a number too.
  CHECK(cli::read_sidecar(sidecar_file("zero.toml", "discount = 0\n")).discount == 0.0);
}

TEST_CASE("a sidecar's problems name --sidecar, the file and the place", "[sidecar]") {
  const auto unknown = sidecar_file("unknown.toml", "horizon = 3\ngamma = 0.5\n");
  CHECK(error_of(unknown) ==
        "--sidecar " + unknown.string() +
            ":2:1: unknown key 'gamma' (a sidecar holds discount and horizon)");
  const auto high = sidecar_file("high.toml", "discount = 1.0\n");
  CHECK(error_of(high) ==
        "--sidecar " + high.string() + ":1:12: discount must be in [0, 1), got 1");
  const auto text = sidecar_file("text.toml", "discount = \"high\"\n");
  CHECK(error_of(text) == "--sidecar " + text.string() + ":1:12: discount must be a number");
  const auto real = sidecar_file("real.toml", "horizon = 2.5\n");
  CHECK(error_of(real) == "--sidecar " + real.string() + ":1:11: horizon must be an integer");
  const auto zero = sidecar_file("zeroh.toml", "horizon = 0\n");
  CHECK(error_of(zero) ==
        "--sidecar " + zero.string() + ":1:11: horizon must be at least 1, got 0");
  const auto syntax = sidecar_file("syntax.toml", "horizon = = 3\n");
  CHECK_THAT(error_of(syntax), Catch::StartsWith("--sidecar " + syntax.string() + ":1:"));
  const auto missing = std::filesystem::temp_directory_path() / "rmdp-test-sidecar" / "none.x";
  CHECK(error_of(missing) == "--sidecar " + missing.string() + ": cannot read it");
}
