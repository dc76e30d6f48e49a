#include "run_record.hpp"

#include <unistd.h>

#include <charconv>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "record_formats.hpp"
#include "rmdp/0_base/base/version.hpp"

namespace rmdp::experiment {
namespace {

using Json = nlohmann::ordered_json;

Json assignments_json(const Assignments& assignments) {
  Json j = Json::object();
  for (const auto& [key, value] : assignments) j[key] = value;
  return j;
}

Json abstraction_json(const abstraction::AbstractionSettings& settings) {
  Json j;
  j["abstracted_types"] =
      settings.abstracted_types ? Json(*settings.abstracted_types) : Json(nullptr);
  j["left_out_predicates"] = settings.left_out_predicates;
  j["explore_by"] = settings.explore_by;
  j["explore_all"] = settings.explore_all;
  j["explore_except"] = Json::array();
  for (const abstraction::ExploreExclusion& e : settings.explore_except)
    j["explore_except"].push_back(to_string(e));
  j["action_variables"] = abstraction::to_string(settings.action_variables);
  j["semantics"] = abstraction::to_string(settings.semantics);
  j["substitution"] = abstraction::to_string(settings.substitution);
  return j;
}

Json settings_json(const RunSpec& run, const ExperimentSettings& effective) {
  const learn::SarsaLambdaParameters& p = effective.parameters.sarsa;
  Json j;
  j["episodes"] = effective.episodes;
  j["max_steps"] = effective.max_steps.value_or(0);
  j["eval_every"] = effective.eval_every;
  j["epsilon"] = p.epsilon;
  j["learning_rate"] = p.learning_rate;
  j["discount"] = p.discount;
  j["trace_decay"] = p.trace_decay;
  j["trace_cutoff"] = p.trace_cutoff;
  j["initial_q"] = p.initial_q;
  j["initial_temperature"] = effective.parameters.initial_temperature_for(run.sources.size());
  j["temperature_step"] = effective.parameters.temperature_step;
  j["abstraction"] = abstraction_json(run.abstraction);
  return j;
}

Json results_json(const RunTaskFacts& facts, const RunResult& result) {
  std::size_t steps = 0;
  for (const agents::EpisodeStatistics& e : result.episodes) steps += e.steps;
  Json j;
  // As `rmdp learn`'s summary names the sizes.
  j["states"] = facts.num_states;
  j["abstract_states"] = facts.num_abstract_states;
  j["abstract_actions"] = facts.num_abstract_actions;
  j["steps"] = steps;
  j["optimal_value"] = facts.optimal_value ? Json(*facts.optimal_value) : Json(nullptr);
  j["policy_values"] = result.policy_values;
  j["policy_counts"] = result.policy_counts;
  return j;
}

void put_csv_field(std::ostream& out, const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) {
    out << field;
    return;
  }
  out << '"';
  for (char c : field) {
    if (c == '"') out << '"';
    out << c;
  }
  out << '"';
}

}  // namespace

std::string run_json(const Study& study, const RunSpec& run, const ExperimentSettings& effective,
                     const RunTaskFacts& facts, const RunResult& result,
                     const std::vector<std::string>& files) {
  const StudyTask& task = study.tasks.at(run.task);
  Json j;
  j["format"] = run_format.name;
  j["format_version"] = run_format.version;
  j["id"] = run.id;
  j["study"] = study.name;
  j["part"] = run.part;
  j["algorithm"] = to_string(effective.algorithm);
  j["task"] = {{"index", task.index},
               {"domain", facts.domain},
               {"domain_file", task.domain_file_as_written},
               {"domain_sha256", task.domain_sha256},
               {"parameters", assignments_json(task.parameters)}};
  j["run"] = run.run;
  // As digits: seeds above 2^53 would lose digits in readers that take JSON numbers as doubles.
  j["seed"] = std::to_string(run.seed());
  j["stage"] = run.stage;
  j["settings"] = settings_json(run, effective);
  j["swept"] = assignments_json(run.swept);
  Json sources = Json::array();
  for (const SourceRun& source : run.sources)
    sources.push_back(
        {{"id", source.id},
         {"task", source.task},
         {"run", source.run},
         {"results", source.results.empty() ? Json(nullptr) : Json(source.results_as_written)}});
  j["sources"] = sources;
  j["rmdp_version"] = rmdp::version();
  const std::string commit = rmdp::git_commit();
  j["git_commit"] = commit == "unknown" ? Json(nullptr) : Json(commit);
  j["results"] = results_json(facts, result);
  j["files"] = files;
  return j.dump(2) + "\n";
}

std::string q_csv(const model::TabularRmdp& model, const learn::QFunction& q) {
  std::ostringstream out;
  out.precision(17);
  out << "state";
  for (ActionId a = 0; a < q.num_actions(); ++a) {
    out << ',';
    put_csv_field(out, model.action_name(a));
  }
  out << '\n';
  for (StateId s = 0; s < q.num_states(); ++s) {
    put_csv_field(out, model.state_name(s));
    for (ActionId a = 0; a < q.num_actions(); ++a) {
      char buffer[32];
      const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, q(s, a));
      out << ',';
      out.write(buffer, end - buffer);
    }
    out << '\n';
  }
  return out.str();
}

std::string provenance_json(const std::string& command, std::size_t shard, std::size_t shards,
                            std::size_t jobs, double wall_seconds,
                            const std::filesystem::path& experiment_file) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  Json j;
  j["format"] = provenance_format.name;
  j["format_version"] = provenance_format.version;
  j["rmdp_version"] = rmdp::version();
  j["command"] = command;
  j["date"] = date;
  j["host"] = host;
  j["shard"] = std::to_string(shard) + "/" + std::to_string(shards);
  j["jobs"] = jobs;
  j["wall_seconds"] = wall_seconds;
  j["experiment_file"] = experiment_file.string();
  std::error_code ec;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  j["working_directory"] = ec ? Json(nullptr) : Json(cwd.string());
  return j.dump(2) + "\n";
}

}  // namespace rmdp::experiment
