#include "rmdp/5_applications/experiment/output.hpp"

#include <charconv>
#include <cmath>
#include <ostream>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"

namespace rmdp::experiment {

const char* const episodes_csv_header =
    "run,seed,episode,policy,past,steps,return,discounted_return,goal,truncated,groundings,"
    "grounding_fallbacks,absent_fallbacks,concrete_value,abstract_value";

namespace {

void put_real(std::string& out, double value) {
  if (std::isnan(value)) return;
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, end);
}

template <typename Integer>
void put_number(std::string& out, Integer value) {
  char buffer[24];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, end);
}

std::string policy_name(const agents::EpisodeStatistics& e) {
  if (e.policy == agents::PolicyKind::past) return "past" + std::to_string(e.past_index + 1);
  return agents::to_string(e.policy);
}

nlohmann::ordered_json settings_json(const abstraction::AbstractionSettings& settings) {
  nlohmann::ordered_json j;
  j["abstracted_types"] = settings.abstracted_types
                              ? nlohmann::ordered_json(*settings.abstracted_types)
                              : nlohmann::ordered_json(nullptr);
  j["left_out_predicates"] = settings.left_out_predicates;
  j["explore_by"] = settings.explore_by;
  j["explore_all"] = settings.explore_all;
  j["explore_except"] = nlohmann::ordered_json::array();
  for (const abstraction::ExploreExclusion& e : settings.explore_except)
    j["explore_except"].push_back(to_string(e));
  j["action_variables"] = abstraction::to_string(settings.action_variables);
  j["semantics"] = abstraction::to_string(settings.semantics);
  j["substitution"] = abstraction::to_string(settings.substitution);
  return j;
}

}  // namespace

void write_episodes_csv(std::ostream& out, const ExperimentResult& result) {
  out << episodes_csv_header << '\n';
  // Each row is made in a buffer and written at once: a study writes a row per episode of every
  // run, and the stream's per-field formatting was most of the time spent persisting a run.
  std::string row;
  for (const RunResult& run : result.runs) {
    for (const agents::EpisodeStatistics& e : run.episodes) {
      row.clear();
      put_number(row, run.run);
      row += ',';
      put_number(row, run.seed);
      row += ',';
      put_number(row, e.episode);
      row += ',';
      row += policy_name(e);
      row += ',';
      if (e.policy == agents::PolicyKind::past) put_number(row, e.past_index + 1);
      row += ',';
      put_number(row, e.steps);
      row += ',';
      put_real(row, e.total_reward);
      row += ',';
      put_real(row, e.discounted_return);
      row += e.goal_reached ? ",1," : ",0,";
      row += e.truncated ? "1," : "0,";
      put_number(row, e.groundings);
      row += ',';
      put_number(row, e.grounding_fallbacks);
      row += ',';
      put_number(row, e.absent_fallbacks);
      row += ',';
      put_real(row, e.concrete_value);
      row += ',';
      put_real(row, e.abstract_value);
      row += '\n';
      out.write(row.data(), static_cast<std::streamsize>(row.size()));
    }
  }
}

namespace {

using Json = nlohmann::ordered_json;

// The learner's parameters and the experiment's schedule.
Json parameters_json(const ExperimentSettings& settings, std::size_t past_policies,
                     std::size_t horizon) {
  const learn::SarsaLambdaParameters& p = settings.parameters.sarsa;
  return {{"epsilon", p.epsilon},
          {"learning_rate", p.learning_rate},
          {"discount", settings.discount.value_or(p.discount)},
          {"trace_decay", p.trace_decay},
          {"trace_cutoff", p.trace_cutoff},
          {"initial_q", p.initial_q},
          {"initial_temperature", settings.parameters.initial_temperature_for(past_policies)},
          {"temperature_step", settings.parameters.temperature_step},
          {"episodes", settings.episodes},
          {"max_steps", settings.max_steps.value_or(horizon)},
          {"runs", settings.runs},
          {"first_run", settings.first_run},
          {"jobs", settings.jobs},
          {"eval_every", settings.eval_every}};
}

// Totals over every episode of every run, and the share of episodes each policy was followed in;
// `steps` receives the total number of steps.
void put_totals(Json& j, const ExperimentResult& result, std::size_t num_past_policies,
                std::size_t& steps_out) {
  std::size_t episodes = 0, steps = 0, goals = 0, groundings = 0, fallbacks = 0, absent = 0;
  double total_return = 0.0, discounted = 0.0;
  std::vector<std::size_t> usage(2 + num_past_policies, 0);
  for (const RunResult& run : result.runs) {
    for (const agents::EpisodeStatistics& e : run.episodes) {
      ++episodes;
      steps += e.steps;
      goals += e.goal_reached;
      groundings += e.groundings;
      fallbacks += e.grounding_fallbacks;
      absent += e.absent_fallbacks;
      total_return += e.total_reward;
      discounted += e.discounted_return;
      const std::size_t j_index = e.policy == agents::PolicyKind::concrete   ? 0
                                  : e.policy == agents::PolicyKind::abstract ? 1
                                                                             : 2 + e.past_index;
      if (j_index < usage.size()) ++usage[j_index];
    }
  }
  const double n = episodes == 0 ? 1.0 : static_cast<double>(episodes);
  j["totals"] = {{"episodes", episodes},
                 {"steps", steps},
                 {"goals_reached", goals},
                 {"groundings", groundings},
                 {"grounding_fallbacks", fallbacks},
                 {"absent_fallbacks", absent},
                 {"mean_return", total_return / n},
                 {"mean_discounted_return", discounted / n}};
  Json shares = Json::object();
  shares["concrete"] = static_cast<double>(usage[0]) / n;
  shares["abstract"] = static_cast<double>(usage[1]) / n;
  for (std::size_t k = 0; k < num_past_policies; ++k)
    shares["past" + std::to_string(k + 1)] = static_cast<double>(usage[2 + k]) / n;
  j["usage_shares"] = shares;
  steps_out = steps;
}

// V* and the last evaluated values of the greedy policies, averaged over runs.
Json final_values_json(const ExperimentResult& result) {
  double concrete = 0.0, abstract = 0.0;
  std::size_t concrete_n = 0, abstract_n = 0;
  for (const RunResult& run : result.runs) {
    for (auto it = run.episodes.rbegin(); it != run.episodes.rend(); ++it) {
      if (!std::isnan(it->concrete_value) || !std::isnan(it->abstract_value)) {
        if (!std::isnan(it->concrete_value)) concrete += it->concrete_value, ++concrete_n;
        if (!std::isnan(it->abstract_value)) abstract += it->abstract_value, ++abstract_n;
        break;
      }
    }
  }
  Json values = Json::object();
  values["optimal"] = result.optimal_value ? Json(*result.optimal_value) : Json(nullptr);
  values["final_concrete"] =
      concrete_n ? Json(concrete / static_cast<double>(concrete_n)) : Json(nullptr);
  values["final_abstract"] =
      abstract_n ? Json(abstract / static_cast<double>(abstract_n)) : Json(nullptr);
  return values;
}

}  // namespace

std::string summary_json(const ExperimentResult& result, const ExperimentSettings& settings,
                         const ExperimentContext& context) {
  nlohmann::ordered_json j;
  j["format"] = "rmdp-learn-summary";
  j["format_version"] = 3;
  j["rmdp_version"] = context.tool_version;
  j["domain_file"] = context.domain_file;
  j["domain"] = context.domain;
  nlohmann::ordered_json task = nlohmann::ordered_json::object();
  for (const auto& [name, value] : context.task) task[name] = value;
  j["task"] = task;
  j["algorithm"] = to_string(settings.algorithm);
  // "settings", as run.json names them ("parameters" are a task's in every other file).
  j["settings"] = parameters_json(settings, context.past_policies.size(), context.horizon);
  // As digits: seeds above 2^53 would lose digits in readers that take JSON numbers as doubles.
  j["seed"] = std::to_string(settings.seed);
  j["abstraction"] = settings_json(context.abstraction);
  j["sizes"] = {{"states", context.num_states},
                {"abstract_states", context.num_abstract_states},
                {"abstract_actions", context.num_abstract_actions}};
  j["past_policies"] = context.past_policies;

  std::size_t steps = 0;
  put_totals(j, result, context.past_policies.size(), steps);
  j["values"] = final_values_json(result);
  j["wall_seconds"] = result.wall_seconds;
  j["steps_per_second"] =
      result.wall_seconds > 0 ? static_cast<double>(steps) / result.wall_seconds : 0.0;
  return j.dump(2) + "\n";
}

void check_results_folder(const std::filesystem::path& dir) {
  check_output_folder(dir);
  std::error_code error;
  if (std::filesystem::is_directory(dir, error)) {
    check_output_file(dir / "episodes.csv");
    check_output_file(dir / "summary.json");
  }
}

void write_results(const std::filesystem::path& dir, const ExperimentResult& result,
                   const ExperimentSettings& settings, const ExperimentContext& context) {
  if (dir.empty()) throw Error("the output folder is empty");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error)
    throw Error("cannot create the output folder \"" + dir.string() + "\": " + error.message());
  const std::string summary = summary_json(result, settings, context);
  // summary.json is the commit record: it is only ever next to the CSV of its own experiment.
  write_files_together(
      {{dir / "episodes.csv", [&](std::ostream& out) { write_episodes_csv(out, result); }},
       {dir / "summary.json", [&](std::ostream& out) { out << summary; }}});
}

}  // namespace rmdp::experiment
