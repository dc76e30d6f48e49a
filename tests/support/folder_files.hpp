#pragma once
// A folder's files and their bytes, to compare output folders byte for byte.

#include <filesystem>
#include <map>
#include <string>

#include "support/test_support.hpp"

namespace rmdp::test {

/// Every file under `dir` (relative path -> content), provenance.json files left out unless
/// `with_provenance`.
inline std::map<std::string, std::string> folder_files(const std::filesystem::path& dir,
                                                       bool with_provenance = false) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    if (!with_provenance && entry.path().filename() == "provenance.json") continue;
    files[std::filesystem::relative(entry.path(), dir).generic_string()] = read_text(entry.path());
  }
  return files;
}

}  // namespace rmdp::test
