#include "sidecar.hpp"

#include <cctype>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include <toml++/toml.h>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::cli {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const toml::source_region& at,
                       const std::string& problem) {
  throw Error("--sidecar " + path.string() + ":" + std::to_string(at.begin.line) + ":" +
              std::to_string(at.begin.column) + ": " + problem);
}

std::string shortest(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

Sidecar read_sidecar(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path))
    throw Error("--sidecar " + path.string() + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  toml::table table;
  try {
    table = toml::parse(text.str(), path.string());
  } catch (const toml::parse_error& e) {
    std::string problem(e.description());
    if (!problem.empty())
      problem[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(problem[0])));
    fail(path, e.source(), problem);
  }
  Sidecar sidecar;
  for (const auto& [key, node] : table) {
    if (key.str() == "discount") {
      const std::optional<double> value = node.value<double>();  // an integer reads as well
      if (!node.is_number() || !value) fail(path, node.source(), "discount must be a number");
      if (!(*value >= 0.0 && *value < 1.0))
        fail(path, node.source(), "discount must be in [0, 1), got " + shortest(*value));
      sidecar.discount = *value;
    } else if (key.str() == "horizon") {
      if (!node.is_integer()) fail(path, node.source(), "horizon must be an integer");
      const std::int64_t value = *node.value<std::int64_t>();
      if (value < 1)
        fail(path, node.source(), "horizon must be at least 1, got " + std::to_string(value));
      sidecar.horizon = static_cast<std::size_t>(value);
    } else {
      fail(path, key.source(),
           "unknown key '" + std::string(key.str()) + "' (a sidecar holds discount and horizon)");
    }
  }
  return sidecar;
}

}  // namespace rmdp::cli
