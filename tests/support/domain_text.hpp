#pragma once
// A small valid domain as text, and helpers to write (variants of) it to a temporary folder.

#include <filesystem>
#include <fstream>
#include <string>

namespace rmdp::test {

/// A 5-cell corridor: `right` moves with probability 0.8, `left` always; goal at a parameter cell.
inline const char* corridor_domain() {
  return R"(domain corridor;
type cell;
constants { 1..5 : cell; }
fluent at(cell);
derived nearGoal;
static next(cell, cell);
facts { next(1, 2); next(2, 3); next(3, 4); next(4, 5); }
parameter goal : cell = 5;
kb {|
nearGoal :- at(C), param(goal, G), D is abs(C - G), D =< 1.
|}
constraint one_place {| at(X), at(Y), X \== Y |}
action right {
  pre {| at(C), next(C, N) |}
  outcome 0.8 { add at(N); del at(C); }
  outcome 0.2 { }
}
action left {
  pre {| at(C), next(N, C) |}
  outcome 1 { add at(N); del at(C); }
}
reward 1 when {| at(C), param(goal, C) |};
goal {| at(C), param(goal, C) |};
initial uniform { at(C) } where {| cell(C), \+ param(goal, C) |};
discount 0.9;
horizon 50;
)";
}

/// Writes `text` to <temp>/rmdp-test-<name>/<file> and returns the path.
inline std::filesystem::path write_domain(const std::string& name, const std::string& text,
                                          const std::string& file = "domain.rmdp") {
  const auto dir = std::filesystem::temp_directory_path() / ("rmdp-test-" + name);
  std::filesystem::create_directories(dir);
  const auto path = dir / file;
  std::ofstream(path) << text;
  return path;
}

/// The corridor with the first occurrence of `from` replaced by `to`.
inline std::string corridor_with(const std::string& from, const std::string& to) {
  std::string text = corridor_domain();
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("corridor_with: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}

}  // namespace rmdp::test
