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
    // rmdp learn
    {"ExperimentSettings::algorithm", "--algo"},
    {"ExperimentSettings::episodes", "--episodes"},
    {"ExperimentSettings::max_steps", "--max-steps"},
    {"ExperimentSettings::runs", "--runs"},
    {"ExperimentSettings::jobs", "--jobs"},
    {"SarsaLambdaParameters::learning_rate", "--learning-rate"},
    {"SarsaLambdaParameters::discount", "--discount"},
    {"SarsaLambdaParameters::trace_decay", "--lambda"},
    {"SarsaLambdaParameters::epsilon", "--epsilon"},
    {"SarsaLambdaParameters::trace_cutoff", "--trace-cutoff"},
    {"SarsaLambdaParameters::initial_q", "--initial-q"},
    {"S2lParameters::initial_temperature", "--tau0"},
    {"S2lParameters::temperature_step", "--delta-tau"},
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
