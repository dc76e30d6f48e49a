#include "setting_flags.hpp"

#include <utility>

namespace rmdp::cli {
namespace {

// One row per library setting a flag of `rmdp` (or of the examples, which share these checks)
// sets. Keep in step with the flags' help and docs/cli.md.
constexpr std::pair<std::string_view, std::string_view> kSettingFlags[] = {
    {"CompileOptions::time_limit", "--time-limit"},
    {"CompileOptions::max_states", "--max-states"},
    {"CompileOptions::memory_budget", "--memory-limit"},
    {"CompileOptions::threads", "--compile-threads"},
    {"confinement::Settings::memory_limit_bytes", "--memory-limit"},
    {"PpddlInputs::problem_file", "--problem"},
    {"PpddlInputs::problem_name", "--problem-name"},
    {"LoweringSettings::problem", "--problem-name"},
    {"PpddlInputs::discount", "--discount"},
    {"PpddlInputs::horizon", "--horizon"},
    {"AbstractionSettings::abstracted_types", "--abstract-types"},
    {"AbstractionSettings::left_out_predicates", "--leave-out"},
    {"AbstractionSettings::explore_by", "--explore-by"},
    {"AbstractionSettings::explore_all", "--explore-all"},
    {"AbstractionSettings::explore_except", "--explore-except"},
    {"AbstractionSettings::action_variables", "--action-variables"},
    // rmdp learn
    {"ExperimentSettings::algorithm", "--algo"},
    {"ExperimentSettings::episodes", "--episodes"},
    {"ExperimentSettings::max_steps", "--max-steps"},
    {"ExperimentSettings::runs", "--runs"},
    {"ExperimentSettings::first_run", "--first-run"},
    {"ExperimentSettings::jobs", "--jobs"},
    {"ExperimentSettings::discount", "--discount"},
    {"SarsaLambdaParameters::learning_rate", "--learning-rate"},
    {"SarsaLambdaParameters::discount", "--discount"},
    {"SarsaLambdaParameters::trace_decay", "--lambda"},
    {"SarsaLambdaParameters::epsilon", "--epsilon"},
    {"SarsaLambdaParameters::trace_cutoff", "--trace-cutoff"},
    {"SarsaLambdaParameters::initial_q", "--initial-q"},
    {"S2lParameters::initial_temperature", "--tau0"},
    {"S2lParameters::temperature_step", "--delta-tau"},
    // rmdp run
    {"StudyRunSettings::out", "--output"},
    {"StudyRunSettings::jobs", "--jobs"},
    {"StudyRunSettings::shard", "--shard"},
    {"StudyRunSettings::shards", "--shard"},
    {"StudyRunSettings::stage", "--stage"},
    {"StudyRunSettings::new_study", "--new-study"},
    {"StudyRunSettings::sync", "--sync"},
    {"SlurmJobSettings::shards", "--shards"},
    {"SlurmJobSettings::jobs", "--jobs"},
    {"SlurmJobSettings::out", "--output"},
    {"SlurmJobSettings::experiment_file", "EXPERIMENT"},
    {"SlurmJobSettings::sbatch_options", "--slurm-option"},
};

}  // namespace

std::optional<std::string_view> flag_of_setting(std::string_view setting) {
  for (const auto& [name, flag] : kSettingFlags)
    if (name == setting) return flag;
  return std::nullopt;
}

std::string settings_message(std::string_view setting, std::string_view problem) {
  if (const auto flag = flag_of_setting(setting))
    return std::string(*flag) + ": " + with_flag_names(std::string(problem));
  return std::string(setting) + " " + std::string(problem);
}

std::string with_flag_names(std::string message) {
  for (const auto& [setting, flag] : kSettingFlags) {
    const std::string named = "(" + std::string(setting);
    for (auto at = message.find(named); at != std::string::npos; at = message.find(named, at)) {
      std::size_t end = at + named.size();
      std::string replacement = "(" + std::string(flag);
      if (message.compare(end, 3, " = ") == 0) {
        end += 3;
        replacement += ' ';  // "(Struct::field = value)" reads "(--flag value)"
      } else if (end >= message.size() || message[end] != ')') {
        at = end;  // a longer name that merely starts with this one
        continue;
      }
      message.replace(at, end - at, replacement);
      at += replacement.size();
    }
  }
  return message;
}

}  // namespace rmdp::cli
