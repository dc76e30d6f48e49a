#pragma once
// Shared by the experiment file tests: a temporary folder with two small domain files (which
// read_experiment_file only hashes), a two-part study, and SHA-256 computed independently of the
// library (OpenSSL's one-shot digest).

#include <catch2/catch.hpp>

#include <openssl/evp.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/experiment_file.hpp"

namespace rmdp::test {

namespace fs = std::filesystem;
using experiment::ExperimentOverride;
using experiment::read_experiment_file;
using experiment::Study;

/// A fresh folder under the system's temporary folder, removed with its contents at the end.
class TempFolder {
 public:
  TempFolder() {
    std::random_device device;
    path_ = fs::temp_directory_path() /
            ("rmdp-experiment-file-" + std::to_string(device()) + "-" + std::to_string(device()));
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

 private:
  fs::path path_;
};

inline std::string sha256_hex(const std::string& bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int size = 0;
  REQUIRE(EVP_Digest(bytes.data(), bytes.size(), digest.data(), &size, EVP_sha256(), nullptr) == 1);
  std::ostringstream hex;
  for (unsigned int i = 0; i < size; ++i) {
    const char* digits = "0123456789abcdef";
    hex << digits[digest[i] >> 4] << digits[digest[i] & 0xf];
  }
  return hex.str();
}

/// A folder with two small domain files (only hashed by read_experiment_file).
struct StudyFixture {
  TempFolder folder;
  StudyFixture() {
    folder.write("a.rmdp", "domain a; // first\n");
    folder.write("b.rmdp", "domain b; // second\n");
  }
  Study read(const std::string& text, const std::vector<ExperimentOverride>& overrides = {}) {
    return read_experiment_file(folder.write("study.toml", text), overrides);
  }
};

inline const std::string two_parts = R"(
[experiment]
name = "demo"
seed = 7
runs = 3
episodes = 20

[[domain]]
file = "a.rmdp"
tasks = { goal = [4, 12, 81] }

[[algorithm]]
name = "concrete"
algorithm = "sarsa"
epsilon = [0.1, 0.2]

[[algorithm]]
name = "s2l"
algorithm = "s2l"
max_steps = 50
)";

}  // namespace rmdp::test
