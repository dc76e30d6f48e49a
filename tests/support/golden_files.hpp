#pragma once
// Golden-file tests of diagnostics: a folder holds one <case>.input (or another extension the
// test names) and one <case>.expect per case; the messages produced for the input must equal the
// expected text byte for byte.
//
// The folder's absolute path (as given and canonical) is replaced by its own name in the messages,
// so that the expected text does not depend on where the checkout lives. A missing .expect, an
// .expect without its .input, and a folder without cases are failures. Run the test program with
// RMDP_WRITE_EXPECT=1 to have a missing .expect written from the actual output (the run still
// fails: read the new file before you commit it).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace rmdp::test {

inline std::string read_golden(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// `text` with every occurrence of `from` replaced by `to`.
inline std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

/// Runs `diagnose` on every <case>.input (<case><input_extension>) of `folder` (in name order)
/// and checks its result, with the folder's path replaced by its name, against <case>.expect.
inline void check_golden_files(
    const std::filesystem::path& folder,
    const std::function<std::string(const std::filesystem::path&)>& diagnose,
    const std::string& input_extension = ".input") {
  namespace fs = std::filesystem;
  INFO("golden files in " << folder.string());
  REQUIRE(fs::is_directory(folder));
  std::vector<fs::path> inputs;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const fs::path& path = entry.path();
    if (path.extension() == input_extension) inputs.push_back(path);
    if (path.extension() == ".expect") {
      INFO(path.filename().string() << " has no " << input_extension);
      CHECK(fs::exists(fs::path(path).replace_extension(input_extension)));
    }
  }
  std::sort(inputs.begin(), inputs.end());
  REQUIRE_FALSE(inputs.empty());
  const std::string name = folder.filename().string();
  const std::string canonical = fs::weakly_canonical(folder).string();
  const bool write_missing = std::getenv("RMDP_WRITE_EXPECT") != nullptr;
  for (const fs::path& input : inputs) {
    const fs::path expect = fs::path(input).replace_extension(".expect");
    INFO("case " << input.filename().string());
    // The longer spelling first, should one contain the other.
    const bool canonical_first = canonical.size() > folder.string().size();
    const std::string& first = canonical_first ? canonical : folder.string();
    const std::string& second = canonical_first ? folder.string() : canonical;
    const std::string actual = replace_all(replace_all(diagnose(input), first, name), second, name);
    if (!fs::exists(expect)) {
      if (write_missing) std::ofstream(expect, std::ios::binary) << actual;
      FAIL_CHECK(expect.filename().string() << " is missing; the actual output is:\n" << actual);
      continue;
    }
    CHECK(actual == read_golden(expect));
  }
}

}  // namespace rmdp::test
