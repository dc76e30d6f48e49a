#include "setting_flags.hpp"

#include <utility>

namespace rmdp::cli {
namespace {

// One row per library setting a flag of `rmdp` (or of the examples, which share these checks)
// sets. Keep in step with the flags' help and docs/cli.md.
constexpr std::pair<std::string_view, std::string_view> kSettingFlags[] = {
    {"CompileOptions::max_states", "--max-states"},
    {"CompileOptions::memory_budget", "--memory-limit"},
    {"AbstractionSettings::abstracted_types", "--abstract-types"},
    {"AbstractionSettings::left_out_predicates", "--leave-out"},
    {"AbstractionSettings::explore_by", "--explore-by"},
};

}  // namespace

std::optional<std::string_view> flag_of_setting(std::string_view setting) {
  for (const auto& [name, flag] : kSettingFlags)
    if (name == setting) return flag;
  return std::nullopt;
}

std::string settings_message(std::string_view setting, std::string_view problem) {
  if (const auto flag = flag_of_setting(setting))
    return std::string(*flag) + ": " + std::string(problem);
  return std::string(setting) + " " + std::string(problem);
}

}  // namespace rmdp::cli
