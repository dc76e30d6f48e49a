// A main() for a fuzz target without libFuzzer: feeds every file named on the command line (or
// found directly in a folder named there) to LLVMFuzzerTestOneInput, in order; `-repeat=N`
// (first argument) runs each N times, for findings that need state built up over many runs. Used by
// the CTest replay of tests/fuzz-regressions/ and of the seed corpora in the normal build; a crash
// or an uncaught exception of the target fails the test.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  long repeat = 1;
  int first = 1;
  if (argc > 1 && std::string_view(argv[1]).starts_with("-repeat=")) {
    repeat = std::strtol(argv[1] + 8, nullptr, 10);
    if (repeat < 1) {
      std::fprintf(stderr, "replay: -repeat=N: expected a positive count\n");
      return 2;
    }
    first = 2;
  }
  for (int i = first; i < argc; ++i) {
    const fs::path arg(argv[i]);
    if (fs::is_directory(arg)) {
      for (const auto& entry : fs::directory_iterator(arg)) {
        if (entry.is_regular_file() && entry.path().filename().string().front() != '.')
          inputs.push_back(fs::absolute(entry.path()));
      }
    } else if (fs::is_regular_file(arg)) {
      inputs.push_back(fs::absolute(arg));
    } else {
      std::fprintf(stderr, "replay: %s: not a file or folder\n", argv[i]);
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  // Paths are absolute: a target's LLVMFuzzerInitialize may change the working folder.
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  for (const fs::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>()};
    if (!in.eof() && in.fail()) {
      std::fprintf(stderr, "replay: cannot read %s\n", path.c_str());
      return 2;
    }
    std::fprintf(stderr, "replay: %s (%zu bytes)\n", path.c_str(), bytes.size());
    for (long r = 0; r < repeat; ++r)
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::fprintf(stderr, "replay: %zu input(s), no crash\n", inputs.size());
  return 0;
}
