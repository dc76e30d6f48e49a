#pragma once
// The stored study the report's tests share: two tasks of one domain; Sarsa with 2 runs per task
// (one missing), a swept part on task 0, S2L-RL with leave-one-out reuse.

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/stored_study.hpp"
#include "study_folder.hpp"
#include "support/golden_files.hpp"

namespace rmdp::test {

using agents::PolicyKind;
using experiment::SourceRun;

inline FolderRun make_run(const std::string& id, const std::string& part,
                          const std::string& algorithm, std::size_t task, std::size_t run,
                          std::vector<double> returns) {
  FolderRun r;
  r.id = id;
  r.part = part;
  r.algorithm = algorithm;
  r.task = task;
  r.run = run;
  r.seed = 100 + run;
  for (std::size_t k = 0; k < returns.size(); ++k)
    r.episodes.push_back(episode(k, returns[k], 2 * returns[k]));
  return r;
}

inline StudyFolder report_study() {
  StudyFolder s;
  s.name = "report";
  s.tasks = {{"grid", {{"goal", "4"}}}, {"grid", {{"goal", "12"}}}};
  s.parts = {{"sarsa", "sarsa", {}, std::nullopt},
             {"eps", "sarsa", {"epsilon"}, std::nullopt},
             {"reuse", "s2l", {}, std::string("s2l")}};
  s.runs.push_back(make_run("a0", "sarsa", "sarsa", 0, 0, {1, 2, 3, 4}));
  s.runs.push_back(make_run("a1", "sarsa", "sarsa", 0, 1, {3, 6, 3, 0}));
  s.runs.push_back(make_run("a2", "sarsa", "sarsa", 1, 0, {0, 0, 1, 1}));
  s.runs.push_back(make_run("a3", "sarsa", "sarsa", 1, 1, {0, 1, 1, 2}));
  s.runs.back().written = false;  // missing
  s.runs.push_back(make_run("b0", "eps", "sarsa", 0, 0, {1, 1, 1, 1}));
  s.runs.back().swept = {{"epsilon", "0.1"}};
  s.runs.push_back(make_run("b1", "eps", "sarsa", 0, 0, {2, 2, 2, 2}));
  s.runs.back().swept = {{"epsilon", "0.2"}};
  FolderRun r0 = make_run("c0", "reuse", "s2l", 0, 0, {1, 1, 1, 1});
  r0.sources = {SourceRun{"s1", 1, 0, {}, ""}};
  r0.episodes[0].policy = PolicyKind::past;
  r0.episodes[1].policy = PolicyKind::past;
  r0.episodes[2].policy = PolicyKind::abstract;
  FolderRun r1 = make_run("c1", "reuse", "s2l", 1, 0, {1, 1, 1, 1});
  r1.sources = {SourceRun{"s0", 0, 0, {}, ""}};
  r1.episodes[3].policy = PolicyKind::past;
  r1.optimal_value = 5.0;
  r1.episodes[1].concrete_value = 0.5;
  r1.episodes[3].concrete_value = 1.5;
  s.runs.push_back(r0);
  s.runs.push_back(r1);
  return s;
}

inline std::string read(const std::filesystem::path& file) {
  return read_golden(file);
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The curves.csv row of (task, part, measure, window, episode) as its fields after the key.
inline std::string curve_row(const std::vector<std::string>& lines, const std::string& key) {
  for (const std::string& line : lines)
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
  return "(no row " + key + ")";
}

struct Loaded {
  std::filesystem::path dir;
  experiment::StoredStudy study;
};

inline Loaded load(const std::string& name) {
  Loaded l;
  l.dir = scratch_folder(name);
  report_study().write(l.dir);
  l.study = experiment::load_stored_study(l.dir);
  return l;
}

}  // namespace rmdp::test
