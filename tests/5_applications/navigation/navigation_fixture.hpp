#pragma once
// What the tests of rmdp::navigation share: the shipped navigation domain and map, compiled tasks
// of it, and the paper's five goals.

#include <filesystem>
#include <string>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::test {

inline const std::filesystem::path source_dir{RMDP_SOURCE_DIR};
inline const std::filesystem::path navigation_path = source_dir / "domains" / "navigation.rmdp";
inline const std::filesystem::path map_path = source_dir / "domains" / "navigation.map";

/// The navigation task with `goal` and `slip` set.
inline domain::CompiledTask compile_goal(int goal, const std::string& slip = "p0") {
  return domain::compile(domain::load_domain(navigation_path.string()),
                         {{"goal", std::to_string(goal)}, {"slip", slip}});
}

inline constexpr int paper_goals[] = {4, 12, 81, 95, 181};

}  // namespace rmdp::test
