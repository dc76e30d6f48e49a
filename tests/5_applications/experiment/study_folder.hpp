#pragma once
// Output folders of studies written by hand in the documented formats (docs/experiments.md,
// "The output folder"), so that reading and reporting them is tested without running a study.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "rmdp/5_applications/experiment/output.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::test {

struct FolderTask {
  FolderTask(std::string domain_ = "grid", experiment::Assignments parameters_ = {},
             std::string file_ = {})
      : domain(std::move(domain_)), parameters(std::move(parameters_)), file(std::move(file_)) {}
  std::string domain;
  experiment::Assignments parameters;
  std::string file;  ///< the domain file; empty: DOMAIN.rmdp
  std::string domain_file() const { return file.empty() ? domain + ".rmdp" : file; }
};

struct FolderPart {
  std::string name;
  std::string algorithm = "sarsa";
  std::vector<std::string> swept;
  std::optional<std::string> transfer_from;  ///< tasks = "others"
};

struct FolderRun {
  std::string id;
  std::string part;
  std::string algorithm = "sarsa";
  std::size_t task = 0;
  std::size_t run = 0;
  std::uint64_t seed = 0;
  experiment::Assignments swept;
  std::vector<experiment::SourceRun> sources;
  std::optional<double> optimal_value;
  std::vector<agents::EpisodeStatistics> episodes;
  bool written = true;  ///< false: listed in study.json but without a folder (missing)
};

/// An episode with the given return and discounted return; the rest zero.
inline agents::EpisodeStatistics episode(std::size_t k, double discounted, double total = 0.0,
                                         agents::PolicyKind policy = agents::PolicyKind::concrete,
                                         std::size_t past_index = 0) {
  agents::EpisodeStatistics e;
  e.episode = k;
  e.discounted_return = discounted;
  e.total_reward = total;
  e.policy = policy;
  e.past_index = past_index;
  e.steps = 10 + k;
  e.goal_reached = discounted > 0;
  return e;
}

struct StudyFolder {
  std::string name = "study";
  std::vector<FolderTask> tasks;
  std::vector<FolderPart> parts;
  std::vector<FolderRun> runs;

  static void write_text(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary);
    out << text;
  }

  nlohmann::ordered_json study_json() const {
    using Json = nlohmann::ordered_json;
    Json j;
    j["format"] = "rmdp-study";
    j["format_version"] = 2;
    j["name"] = name;
    j["experiment_file"] = name + ".toml";
    j["resolved"] = Json::object();
    j["seed"] = "1";
    j["tasks"] = Json::array();
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      Json parameters = Json::object();
      for (const auto& [k, v] : tasks[t].parameters) parameters[k] = v;
      j["tasks"].push_back({{"index", t},
                            {"domain_file", tasks[t].domain_file()},
                            {"domain_sha256", std::string(64, '0')},
                            {"parameters", parameters}});
    }
    j["parts"] = Json::array();
    for (const FolderPart& p : parts) {
      Json transfer = p.transfer_from ? Json{{"from", *p.transfer_from},
                                             {"tasks", "others"},
                                             {"experiment", nullptr},
                                             {"results", nullptr}}
                                      : Json(nullptr);
      j["parts"].push_back({{"name", p.name},
                            {"algorithm", p.algorithm},
                            {"swept", p.swept},
                            {"transfer", transfer}});
    }
    j["runs"] = Json::array();
    for (const FolderRun& r : runs) {
      Json swept = Json::object();
      for (const auto& [k, v] : r.swept) swept[k] = v;
      j["runs"].push_back({{"id", r.id},
                           {"part", r.part},
                           {"task", r.task},
                           {"run", r.run},
                           {"stage", r.sources.empty() ? 0 : 1},
                           {"swept", swept}});
    }
    return j;
  }

  nlohmann::ordered_json run_json(const FolderRun& r) const {
    using Json = nlohmann::ordered_json;
    Json parameters = Json::object();
    for (const auto& [k, v] : tasks[r.task].parameters) parameters[k] = v;
    Json swept = Json::object();
    for (const auto& [k, v] : r.swept) swept[k] = v;
    Json sources = Json::array();
    for (const experiment::SourceRun& s : r.sources)
      sources.push_back(
          {{"id", s.id},
           {"task", s.task},
           {"run", s.run},
           {"results", s.results.empty() ? Json(nullptr) : Json(s.results.string())}});
    return Json{{"format", "rmdp-run"},
                {"format_version", 2},
                {"id", r.id},
                {"study", name},
                {"part", r.part},
                {"algorithm", r.algorithm},
                {"task",
                 {{"index", r.task},
                  {"domain", tasks[r.task].domain},
                  {"domain_file", tasks[r.task].domain_file()},
                  {"domain_sha256", std::string(64, '0')},
                  {"parameters", parameters}}},
                {"run", r.run},
                {"seed", std::to_string(r.seed)},
                {"stage", r.sources.empty() ? 0 : 1},
                {"settings", Json::object()},
                {"swept", swept},
                {"sources", sources},
                {"rmdp_version", "0"},
                {"git_commit", nullptr},
                {"results",
                 {{"num_states", 4},
                  {"num_abstract_states", 2},
                  {"num_abstract_actions", 3},
                  {"steps", 0},
                  {"optimal_value", r.optimal_value ? Json(*r.optimal_value) : Json(nullptr)},
                  {"policy_values", Json::array()},
                  {"policy_counts", Json::array()}}},
                {"files", {"episodes.csv"}}};
  }

  static std::string episodes_csv(const FolderRun& r) {
    experiment::ExperimentResult result;
    experiment::RunResult run;
    run.run = r.run;
    run.seed = r.seed;
    run.episodes = r.episodes;
    result.runs.push_back(run);
    std::ostringstream text;
    experiment::write_episodes_csv(text, result);
    return text.str();
  }

  void write(const std::filesystem::path& dir) const {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "runs");
    write_text(dir / "study.json", study_json().dump(2));
    for (const FolderRun& r : runs) {
      if (!r.written) continue;
      const std::filesystem::path folder = dir / "runs" / r.id;
      std::filesystem::create_directories(folder);
      write_text(folder / "episodes.csv", episodes_csv(r));
      write_text(folder / "run.json", run_json(r).dump(2));
    }
  }
};

/// A fresh folder for one test under the build's temporary folder.
inline std::filesystem::path scratch_folder(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("rmdp-test-" + name + "-" + std::to_string(::getpid()));
}

}  // namespace rmdp::test
