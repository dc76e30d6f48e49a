#include "rmdp/5_applications/experiment/stored_study.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "record_formats.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/output.hpp"

namespace rmdp::experiment {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

[[noreturn]] void fail(const fs::path& file, const std::string& problem) {
  throw Error(file.string() + ": " + problem);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(file, "cannot be read");
  return text.str();
}

Json read_json(const fs::path& file) {
  try {
    return Json::parse(read_text(file));
  } catch (const Json::parse_error& e) {
    fail(file, std::string("not valid JSON: ") + e.what());
  }
}

// The member `key` of `object`, which must be there; `where` names the object in messages.
const Json& member(const fs::path& file, const Json& object, const std::string& where,
                   const char* key) {
  if (!object.is_object()) fail(file, where + " must be an object");
  const auto it = object.find(key);
  if (it == object.end()) fail(file, where + " has no \"" + key + "\"");
  return *it;
}

std::string text_of(const fs::path& file, const Json& value, const std::string& what) {
  if (!value.is_string()) fail(file, what + " must be a string");
  return value.get<std::string>();
}

std::size_t count_of(const fs::path& file, const Json& value, const std::string& what) {
  if (!value.is_number_unsigned()) fail(file, what + " must be a non-negative integer");
  return value.get<std::size_t>();
}

std::uint64_t seed_of(const fs::path& file, const Json& value, const std::string& what) {
  const std::string digits = text_of(file, value, what);
  std::uint64_t seed = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), seed);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size())
    fail(file, what + " must be a string of decimal digits below 2^64, got \"" + digits + "\"");
  return seed;
}

// Values as the experiment file wrote them: strings as they are, numbers and lists as JSON text.
Assignments assignments_of(const fs::path& file, const Json& value, const std::string& what) {
  if (!value.is_object()) fail(file, what + " must be an object");
  Assignments out;
  for (const auto& [key, v] : value.items())
    out.emplace_back(key, v.is_string() ? v.get<std::string>() : v.dump());
  return out;
}

Algorithm algorithm_of(const fs::path& file, const Json& value, const std::string& what) {
  const std::string name = text_of(file, value, what);
  for (Algorithm a : {Algorithm::sarsa, Algorithm::active, Algorithm::passive, Algorithm::s2l})
    if (name == to_string(a)) return a;
  fail(file, what + " must be sarsa, active, passive or s2l, got \"" + name + "\"");
}

std::optional<TransferSource> transfer_of(const fs::path& file, const Json& value,
                                          const std::string& what) {
  if (value.is_null()) return std::nullopt;
  TransferSource t;
  t.part = text_of(file, member(file, value, what, "from"), what + ".from");
  const std::string tasks = text_of(file, member(file, value, what, "tasks"), what + ".tasks");
  if (tasks != "all" && tasks != "others")
    fail(file, what + ".tasks must be \"all\" or \"others\", got \"" + tasks + "\"");
  t.include_own_task = tasks == "all";
  if (const auto vary = value.find("vary"); vary != value.end()) {
    if (!vary->is_array()) fail(file, what + ".vary must be an array of task parameter names");
    for (std::size_t i = 0; i < vary->size(); ++i)
      t.vary.push_back(text_of(file, (*vary)[i], what + ".vary[" + std::to_string(i) + "]"));
  }
  for (const char* key : {"experiment", "results"}) {
    const auto it = value.find(key);
    if (it == value.end() || it->is_null()) continue;
    const std::string text = text_of(file, *it, what + "." + key);
    (std::string(key) == "experiment" ? t.experiment : t.results) = text;
    (std::string(key) == "experiment" ? t.experiment_as_written : t.results_as_written) = text;
  }
  return t;
}

std::vector<StudyTask> tasks_of(const fs::path& file, const Json& study) {
  const Json& tasks = member(file, study, "the study", "tasks");
  if (!tasks.is_array()) fail(file, "\"tasks\" must be an array");
  std::vector<StudyTask> out;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const std::string where = "tasks[" + std::to_string(i) + "]";
    StudyTask t;
    t.index = count_of(file, member(file, tasks[i], where, "index"), where + ".index");
    if (t.index != i) fail(file, where + ".index must be " + std::to_string(i));
    t.domain_file_as_written = text_of(file, member(file, tasks[i], where, "domain_file"), where);
    t.domain_file = t.domain_file_as_written;
    t.domain_sha256 = text_of(file, member(file, tasks[i], where, "domain_sha256"), where);
    t.parameters =
        assignments_of(file, member(file, tasks[i], where, "parameters"), where + ".parameters");
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<StudyPart> parts_of(const fs::path& file, const Json& study) {
  const Json& parts = member(file, study, "the study", "parts");
  if (!parts.is_array()) fail(file, "\"parts\" must be an array");
  std::vector<StudyPart> out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string where = "parts[" + std::to_string(i) + "]";
    StudyPart p;
    p.name = text_of(file, member(file, parts[i], where, "name"), where + ".name");
    p.algorithm = algorithm_of(file, member(file, parts[i], where, "algorithm"), where);
    const Json& swept = member(file, parts[i], where, "swept");
    if (!swept.is_array()) fail(file, where + ".swept must be an array");
    for (const Json& name : swept) p.swept.push_back(text_of(file, name, where + ".swept[]"));
    const auto transfer = parts[i].find("transfer");
    if (transfer != parts[i].end()) p.transfer = transfer_of(file, *transfer, where + ".transfer");
    out.push_back(std::move(p));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// episodes.csv

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t from = 0;
  for (std::size_t at; (at = line.find(',', from)) != std::string_view::npos; from = at + 1)
    fields.push_back(line.substr(from, at - from));
  fields.push_back(line.substr(from));
  return fields;
}

struct CsvLine {
  const fs::path& file;
  std::size_t line;
  [[noreturn]] void fail(const std::string& problem) const {
    throw Error(file.string() + ":" + std::to_string(line) + ": " + problem);
  }
  template <typename T>
  T integer(std::string_view field, const char* column) const {
    T value{};
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (field.empty() || error != std::errc() || end != field.data() + field.size())
      fail(std::string(column) + ": expected a non-negative integer, got \"" + std::string(field) +
           "\"");
    return value;
  }
  // An empty field is NaN (not evaluated) where `empty_is_nan`.
  double real(std::string_view field, const char* column, bool empty_is_nan) const {
    if (field.empty() && empty_is_nan) return std::numeric_limits<double>::quiet_NaN();
    double value = 0.0;
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (field.empty() || error != std::errc() || end != field.data() + field.size())
      fail(std::string(column) + ": expected a number, got \"" + std::string(field) + "\"");
    return value;
  }
  bool flag(std::string_view field, const char* column) const {
    if (field != "0" && field != "1")
      fail(std::string(column) + ": expected 0 or 1, got \"" + std::string(field) + "\"");
    return field == "1";
  }
};

agents::EpisodeStatistics episode_of(const CsvLine& at, const std::vector<std::string_view>& f) {
  agents::EpisodeStatistics e;
  e.episode = at.integer<std::size_t>(f[2], "episode");
  if (f[3] == "concrete" || f[3] == "abstract") {
    e.policy = f[3] == "concrete" ? agents::PolicyKind::concrete : agents::PolicyKind::abstract;
    if (!f[4].empty()) at.fail("past: must be empty for policy " + std::string(f[3]));
  } else if (f[3].substr(0, 4) == "past") {
    e.policy = agents::PolicyKind::past;
    const std::size_t past = at.integer<std::size_t>(f[4], "past");
    if (past == 0 || f[3] != "past" + std::to_string(past))
      at.fail("past: \"" + std::string(f[4]) + "\" does not match policy \"" + std::string(f[3]) +
              "\"");
    e.past_index = past - 1;
  } else {
    at.fail("policy: expected concrete, abstract or pastN, got \"" + std::string(f[3]) + "\"");
  }
  e.steps = at.integer<std::size_t>(f[5], "steps");
  e.total_reward = at.real(f[6], "return", false);
  e.discounted_return = at.real(f[7], "discounted_return", false);
  e.goal_reached = at.flag(f[8], "goal");
  e.truncated = at.flag(f[9], "truncated");
  e.groundings = at.integer<std::size_t>(f[10], "groundings");
  e.grounding_fallbacks = at.integer<std::size_t>(f[11], "grounding_fallbacks");
  e.absent_fallbacks = at.integer<std::size_t>(f[12], "absent_fallbacks");
  e.concrete_value = at.real(f[13], "concrete_value", true);
  e.abstract_value = at.real(f[14], "abstract_value", true);
  return e;
}

std::vector<agents::EpisodeStatistics> read_episodes(const fs::path& file, std::size_t run,
                                                     std::uint64_t seed) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot be read");
  const std::size_t columns = split(episodes_csv_header).size();
  std::vector<agents::EpisodeStatistics> episodes;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    const CsvLine at{file, ++number};
    if (number == 1) {
      if (line != episodes_csv_header)
        at.fail("expected the header \"" + std::string(episodes_csv_header) + "\"");
      continue;
    }
    const std::vector<std::string_view> f = split(line);
    if (f.size() != columns)
      at.fail("expected " + std::to_string(columns) + " fields, got " + std::to_string(f.size()));
    if (at.integer<std::size_t>(f[0], "run") != run)
      at.fail("run: expected " + std::to_string(run) + " (run.json), got " + std::string(f[0]));
    if (at.integer<std::uint64_t>(f[1], "seed") != seed)
      at.fail("seed: expected " + std::to_string(seed) + " (run.json), got " + std::string(f[1]));
    agents::EpisodeStatistics e = episode_of(at, f);
    if (e.episode != episodes.size())
      at.fail("episode: expected " + std::to_string(episodes.size()) + ", got " +
              std::to_string(e.episode));
    episodes.push_back(e);
  }
  if (in.bad()) fail(file, "cannot be read");
  if (number == 0) fail(file, "is empty (expected the header)");
  return episodes;
}

// ---------------------------------------------------------------------------------------------
// run.json

struct Listed {
  std::string id;
  std::string part;
  std::size_t task = 0;
  std::size_t run = 0;
  Assignments swept;
};

std::vector<Listed> runs_of(const fs::path& file, const Json& study, std::size_t num_tasks,
                            const std::set<std::string>& parts) {
  const Json& runs = member(file, study, "the study", "runs");
  if (!runs.is_array()) fail(file, "\"runs\" must be an array");
  std::vector<Listed> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string where = "runs[" + std::to_string(i) + "]";
    Listed l;
    l.id = text_of(file, member(file, runs[i], where, "id"), where + ".id");
    // The id names a folder: nothing in it may leave runs/.
    if (l.id.empty() || l.id.find('/') != std::string::npos || l.id[0] == '.')
      fail(file, where + ".id \"" + l.id + "\" is not a run id");
    if (!ids.insert(l.id).second) fail(file, where + ".id \"" + l.id + "\" is listed twice");
    l.part = text_of(file, member(file, runs[i], where, "part"), where + ".part");
    if (!parts.count(l.part)) fail(file, where + ".part \"" + l.part + "\" is not a part");
    l.task = count_of(file, member(file, runs[i], where, "task"), where + ".task");
    if (l.task >= num_tasks) fail(file, where + ".task is not a task's index");
    l.run = count_of(file, member(file, runs[i], where, "run"), where + ".run");
    const auto swept = runs[i].find("swept");
    if (swept != runs[i].end()) l.swept = assignments_of(file, *swept, where + ".swept");
    out.push_back(std::move(l));
  }
  return out;
}

std::vector<SourceRun> sources_of(const fs::path& file, const Json& value) {
  if (!value.is_array()) fail(file, "\"sources\" must be an array");
  std::vector<SourceRun> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string where = "sources[" + std::to_string(i) + "]";
    SourceRun s;
    s.id = text_of(file, member(file, value[i], where, "id"), where + ".id");
    s.task = count_of(file, member(file, value[i], where, "task"), where + ".task");
    s.run = count_of(file, member(file, value[i], where, "run"), where + ".run");
    const auto results = value[i].find("results");
    if (results != value[i].end() && !results->is_null()) {
      s.results_as_written = text_of(file, *results, where + ".results");
      s.results = s.results_as_written;
    }
    out.push_back(std::move(s));
  }
  return out;
}

// What must agree between study.json's listing and the run's own record.
template <typename T>
void expect_same(const fs::path& file, const char* key, const T& found, const T& listed) {
  if (!(found == listed)) fail(file, std::string("\"") + key + "\" differs from study.json's");
}

StoredRun read_run(const fs::path& folder, const Listed& listed, const StudyPart& part) {
  const fs::path file = folder / "run.json";
  const Json j = read_json(file);
  if (const std::string problem = record_format_problem(j, run_format); !problem.empty())
    fail(file, problem);
  StoredRun r;
  r.folder = folder;
  r.id = text_of(file, member(file, j, "the run", "id"), "\"id\"");
  expect_same(file, "id", r.id, listed.id);
  r.part = text_of(file, member(file, j, "the run", "part"), "\"part\"");
  expect_same(file, "part", r.part, listed.part);
  r.algorithm = algorithm_of(file, member(file, j, "the run", "algorithm"), "\"algorithm\"");
  expect_same(file, "algorithm", r.algorithm, part.algorithm);
  const Json& task = member(file, j, "the run", "task");
  r.task = count_of(file, member(file, task, "\"task\"", "index"), "task.index");
  expect_same(file, "task", r.task, listed.task);
  r.domain = text_of(file, member(file, task, "\"task\"", "domain"), "task.domain");
  r.run = count_of(file, member(file, j, "the run", "run"), "\"run\"");
  expect_same(file, "run", r.run, listed.run);
  r.seed = seed_of(file, member(file, j, "the run", "seed"), "\"seed\"");
  r.swept = assignments_of(file, member(file, j, "the run", "swept"), "\"swept\"");
  const auto sources = j.find("sources");
  if (sources != j.end()) r.sources = sources_of(file, *sources);
  const Json& results = member(file, j, "the run", "results");
  // The previous record named the sizes num_states, ...
  const bool previous = j.at("format") == run_format.previous;
  const auto size = [&](const char* key, const char* previous_key) {
    const char* k = previous ? previous_key : key;
    return count_of(file, member(file, results, "\"results\"", k), std::string("results.") + k);
  };
  r.num_states = size("states", "num_states");
  r.num_abstract_states = size("abstract_states", "num_abstract_states");
  r.num_abstract_actions = size("abstract_actions", "num_abstract_actions");
  const Json& optimal = member(file, results, "\"results\"", "optimal_value");
  if (!optimal.is_null()) {
    if (!optimal.is_number()) fail(file, "results.optimal_value must be a number or null");
    r.optimal_value = optimal.get<double>();
  }
  const Json& files = member(file, j, "the run", "files");
  if (!files.is_array()) fail(file, "\"files\" must be an array");
  bool has_episodes = false;
  for (const Json& name : files) {
    const std::string f = text_of(file, name, "files[]");
    has_episodes |= f == "episodes.csv";
    r.has_abstract_policy |= f == "abstract_policy.json";
    r.has_q |= f == "q.csv";
  }
  if (!has_episodes) fail(file, "\"files\" does not list episodes.csv");
  r.episodes = read_episodes(folder / "episodes.csv", r.run, r.seed);
  return r;
}

}  // namespace

StoredStudy load_stored_study(const fs::path& dir) {
  const fs::path manifest = dir / "study.json";
  std::error_code error;
  if (!fs::is_regular_file(manifest, error))
    throw Error("\"" + dir.string() + "\" is not a study's output folder: it has no study.json");
  const Json study = read_json(manifest);
  if (const std::string problem = record_format_problem(study, study_format); !problem.empty())
    fail(manifest, problem);
  StoredStudy out;
  out.name = text_of(manifest, member(manifest, study, "the study", "name"), "\"name\"");
  out.tasks = tasks_of(manifest, study);
  out.parts = parts_of(manifest, study);
  std::map<std::string, const StudyPart*> parts;
  std::set<std::string> part_names;
  for (const StudyPart& p : out.parts) {
    if (!parts.emplace(p.name, &p).second) fail(manifest, "part \"" + p.name + "\" appears twice");
    part_names.insert(p.name);
  }
  const std::vector<Listed> listed = runs_of(manifest, study, out.tasks.size(), part_names);

  const fs::path runs_dir = dir / "runs";
  std::set<std::string> ids;
  for (const Listed& l : listed) {
    ids.insert(l.id);
    const fs::path folder = runs_dir / l.id;
    // A run folder is published whole, with run.json last: without it the run is not finished.
    if (!fs::is_regular_file(folder / "run.json", error)) {
      out.missing.push_back({l.id, l.part, l.task, l.run});
      continue;
    }
    out.runs.push_back(read_run(folder, l, *parts.at(l.part)));
  }
  if (fs::is_directory(runs_dir, error)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(runs_dir, error)) {
      const std::string name = entry.path().filename().string();
      // .tmp-* are runs being published (or left by a killed process), not results.
      if (name.rfind(".tmp-", 0) == 0 || ids.count(name)) continue;
      ++out.ignored_folders;
    }
    if (error) throw Error("cannot list \"" + runs_dir.string() + "\": " + error.message());
  }
  return out;
}

}  // namespace rmdp::experiment
