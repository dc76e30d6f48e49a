#include <catch2/catch.hpp>

#include <cctype>
#include <string>

#include "rmdp/0_base/base/version.hpp"

TEST_CASE("version() is the project's version and agrees with the number constants",
          "[base][version]") {
  CHECK(std::string(rmdp::version()) == RMDP_PROJECT_VERSION);
  CHECK(std::string(rmdp::version()) == std::to_string(rmdp::version_major) + "." +
                                            std::to_string(rmdp::version_minor) + "." +
                                            std::to_string(rmdp::version_patch));
  static_assert(rmdp::version()[0] != '\0');  // usable at compile time
}

TEST_CASE("git_commit() is a full commit hash or \"unknown\"", "[base][version]") {
  const std::string commit = rmdp::git_commit();
  if (commit == "unknown") {
    CHECK_FALSE(rmdp::git_tree_dirty());
    return;
  }
  CHECK(commit.size() == 40);
  for (const char c : commit)
    CHECK((std::isdigit(static_cast<unsigned char>(c)) || (c >= 'a' && c <= 'f')));
}
