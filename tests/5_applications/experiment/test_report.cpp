// The report of a stored study written by hand: the tidy table, curves and CIs against hand
// computations, windows, missing runs, the transfer matrix, the figure scripts and gnuplot.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/curves.hpp"
#include "rmdp/5_applications/experiment/figures.hpp"
#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "rmdp/5_applications/experiment/report.hpp"
#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/tidy_csv.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"
#include "study_folder.hpp"
#include "support/golden_files.hpp"

namespace fs = std::filesystem;
using rmdp::agents::PolicyKind;
using rmdp::experiment::SourceRun;
using rmdp::test::episode;
using rmdp::test::FolderRun;
using rmdp::test::StudyFolder;

namespace {

FolderRun make_run(const std::string& id, const std::string& part, const std::string& algorithm,
                   std::size_t task, std::size_t run, std::vector<double> returns) {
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

// Two tasks of one domain; Sarsa with 2 runs per task, a swept part on task 0, S2L-RL with reuse
// (leave-one-out, each task's source the other task), one run missing.
StudyFolder study() {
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
  r0.sources = {SourceRun{"s1", 1, 0, {}}};
  r0.episodes[0].policy = PolicyKind::past;
  r0.episodes[1].policy = PolicyKind::past;
  r0.episodes[2].policy = PolicyKind::abstract;
  FolderRun r1 = make_run("c1", "reuse", "s2l", 1, 0, {1, 1, 1, 1});
  r1.sources = {SourceRun{"s0", 0, 0, {}}};
  r1.episodes[3].policy = PolicyKind::past;
  r1.optimal_value = 5.0;
  r1.episodes[1].concrete_value = 0.5;
  r1.episodes[3].concrete_value = 1.5;
  s.runs.push_back(r0);
  s.runs.push_back(r1);
  return s;
}

std::string read(const fs::path& file) {
  return rmdp::test::read_golden(file);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The curves.csv row of (task, part, measure, window, episode) as its fields after the key.
std::string curve_row(const std::vector<std::string>& lines, const std::string& key) {
  for (const std::string& line : lines)
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
  return "(no row " + key + ")";
}

struct Loaded {
  fs::path dir;
  rmdp::experiment::StoredStudy study;
};

Loaded load(const std::string& name) {
  Loaded l{rmdp::test::scratch_folder(name), {}};
  study().write(l.dir);
  l.study = rmdp::experiment::load_stored_study(l.dir);
  return l;
}

}  // namespace

TEST_CASE("runs.csv has the study's columns and one row per episode", "[report]") {
  const Loaded l = load("report-runs");
  std::ostringstream out;
  rmdp::experiment::write_runs_csv(out, l.study);
  const std::vector<std::string> lines = lines_of(out.str());
  REQUIRE(lines.size() == 1 + 7 * 4);  // 7 finished runs of 4 episodes
  CHECK(lines[0] ==
        "domain,task.goal,part,algorithm,param.epsilon,run,seed,episode,policy,past,steps,return,"
        "discounted_return,goal,truncated,groundings,grounding_fallbacks,absent_fallbacks,"
        "concrete_value,abstract_value");
  CHECK(lines[1] == "grid,4,sarsa,sarsa,,0,100,0,concrete,,10,2,1,1,0,0,0,0,,");
  CHECK(lines[9] == "grid,12,sarsa,sarsa,,0,100,0,concrete,,10,0,0,0,0,0,0,0,,");
  CHECK(lines[13] == "grid,4,eps,sarsa,0.1,0,100,0,concrete,,10,2,1,1,0,0,0,0,,");
  CHECK(lines[21] == "grid,4,reuse,s2l,,0,100,0,past1,1,10,2,1,1,0,0,0,0,,");
  CHECK(lines[28] == "grid,12,reuse,s2l,,0,100,3,past1,1,13,2,1,1,0,0,0,0,1.5,");
  fs::remove_all(l.dir);
}

TEST_CASE("csv fields with commas or quotes are quoted", "[report]") {
  CHECK(rmdp::experiment::csv_field("plain") == "plain");
  CHECK(rmdp::experiment::csv_field("[\"a\",\"b\"]") == "\"[\"\"a\"\",\"\"b\"\"]\"");
  CHECK(rmdp::experiment::csv_number(0.1) == "0.1");
  CHECK(rmdp::experiment::csv_number(std::nan("")).empty());
}

TEST_CASE("groups are per task, then all tasks of the domain, per part and grid point",
          "[report]") {
  const Loaded l = load("report-groups");
  const std::vector<rmdp::experiment::RunGroup> groups = rmdp::experiment::group_runs(l.study);
  std::vector<std::string> names;
  for (const auto& g : groups)
    names.push_back((g.task ? std::to_string(*g.task) : std::string("all")) + " " + g.part->name +
                    " " + rmdp::experiment::assignments_label(g.swept) + " " +
                    std::to_string(g.runs.size()));
  CHECK(names == std::vector<std::string>{"0 sarsa  2", "0 eps epsilon=0.1 1",
                                          "0 eps epsilon=0.2 1", "0 reuse  1", "1 sarsa  1",
                                          "1 reuse  1", "all sarsa  3", "all eps epsilon=0.1 1",
                                          "all eps epsilon=0.2 1", "all reuse  2"});
  fs::remove_all(l.dir);
}

TEST_CASE("curves are the mean, sd and t-based CI over runs per episode and window", "[report]") {
  const Loaded l = load("report-curves");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto curves = rmdp::experiment::all_curves(groups, {1, 3});
  std::ostringstream out;
  rmdp::experiment::write_curves_csv(out, l.study, curves);
  const std::vector<std::string> lines = lines_of(out.str());
  CHECK(lines[0] ==
        "domain,task,task.goal,part,algorithm,param.epsilon,measure,window,episode,n,mean,sd,"
        "ci95");
  // Task 0, Sarsa, episode 1: runs 2 and 6 -> mean 4, sd 2*sqrt(2), ci 12.7062 * 2.
  std::istringstream row(curve_row(lines, "grid,0,4,sarsa,sarsa,,discounted_return,1,1,"));
  std::string n, mean, sd, ci;
  std::getline(row, n, ',');
  std::getline(row, mean, ',');
  std::getline(row, sd, ',');
  std::getline(row, ci, ',');
  CHECK(n == "2");
  CHECK(mean == "4");
  CHECK(std::stod(sd) == Approx(2 * std::sqrt(2.0)));
  CHECK(std::stod(ci) == Approx(12.7062 * 2.0).epsilon(1e-5));
  // Window 3 at episode 0 (clipped to 0..1): run means 1.5 and 4.5.
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,discounted_return,3,0,").rfind("2,3,", 0) == 0);
  // All tasks: the three finished Sarsa runs at episode 3: 4, 0, 1.
  CHECK(curve_row(lines, "grid,all,,sarsa,sarsa,,discounted_return,1,3,").rfind("3,", 0) == 0);
  std::istringstream all(curve_row(lines, "grid,all,,sarsa,sarsa,,discounted_return,1,3,"));
  std::getline(all, n, ',');
  std::getline(all, mean, ',');
  CHECK(std::stod(mean) == Approx(5.0 / 3));
  // Cumulative: 1+2+3 and 3+6+3 at episode 2.
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,cumulative_discounted_return,1,2,")
            .rfind("2,9,", 0) == 0);
  // The cumulative and value curves are not smoothed.
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,cumulative_discounted_return,3,0,")
            .rfind("(no row", 0) == 0);
  // Values only where evaluated: episodes 1 and 3 of task 1's reuse run.
  CHECK(curve_row(lines, "grid,1,12,reuse,s2l,,concrete_value,1,1,") == "1,0.5,,");
  CHECK(curve_row(lines, "grid,1,12,reuse,s2l,,concrete_value,1,3,") == "1,1.5,,");
  CHECK(curve_row(lines, "grid,1,12,reuse,s2l,,concrete_value,1,2,").rfind("(no row", 0) == 0);
  // Policy usage of S2L-RL: task 0's run followed a past policy in episodes 0 and 1.
  CHECK(curve_row(lines, "grid,0,4,reuse,s2l,,policy_past,1,1,") == "1,1,,");
  CHECK(curve_row(lines, "grid,0,4,reuse,s2l,,policy_abstract,1,2,") == "1,1,,");
  CHECK(curve_row(lines, "grid,0,4,sarsa,sarsa,,policy_past,1,1,").rfind("(no row", 0) == 0);
  // Swept points are told apart.
  CHECK(curve_row(lines, "grid,0,4,eps,sarsa,0.2,return,1,0,") == "1,4,,");
  fs::remove_all(l.dir);
}

TEST_CASE("the transfer matrix counts past policies by their source task", "[report]") {
  const Loaded l = load("report-transfer");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto matrices = rmdp::experiment::transfer_matrices(l.study, groups);
  REQUIRE(matrices.size() == 1);
  const auto& m = matrices[0];
  CHECK(m.part->name == "reuse");
  CHECK(m.targets == std::vector<std::size_t>{0, 1});
  REQUIRE(m.sources.size() == 2);
  CHECK(m.sources[0].label == "goal=4");
  CHECK(m.sources[1].label == "goal=12");
  CHECK(m.share == std::vector<std::vector<double>>{{0.0, 0.5}, {0.25, 0.0}});
  fs::remove_all(l.dir);
}

TEST_CASE("the report writes its tables and summary, with the missing runs", "[report]") {
  const Loaded l = load("report-write");
  rmdp::experiment::ReportSettings settings;
  settings.out = l.dir / "report";
  settings.windows = {3};
  settings.figures = false;
  const auto outcome = rmdp::experiment::write_report(l.study, settings);
  CHECK(outcome.files == std::vector<fs::path>{settings.out / "runs.csv",
                                               settings.out / "curves.csv",
                                               settings.out / "summary.json"});
  CHECK(!fs::exists(settings.out / "figures"));
  const nlohmann::json summary = nlohmann::json::parse(read(settings.out / "summary.json"));
  CHECK(summary["format"] == "rmdp-report/1");
  CHECK(summary["confidence_interval"].get<std::string>().find("t(0.975, n-1)") !=
        std::string::npos);
  CHECK(summary["windows"] == nlohmann::json({1, 3}));
  CHECK(summary["runs"]["expected"] == 8);
  CHECK(summary["runs"]["finished"] == 7);
  CHECK(summary["runs"]["missing"] == 1);
  REQUIRE(summary["missing"].size() == 1);
  CHECK(summary["missing"][0]["id"] == "a3");
  const nlohmann::json& g = summary["groups"][0];  // task 0, sarsa
  CHECK(g["part"] == "sarsa");
  CHECK(g["runs"] == 2);
  CHECK(g["early_episodes"] == 1);
  // Early: episode 0 of both runs (1, 3); final: the last (4, 0).
  CHECK(g["discounted_return"]["early"]["mean"] == 2.0);
  CHECK(g["discounted_return"]["final"]["mean"] == 2.0);
  CHECK(g["discounted_return"]["final"]["sd"].get<double>() == Approx(std::sqrt(8.0)));
  CHECK(g["discounted_return"]["final"]["ci95"].get<double>() ==
        Approx(12.7062 * 2.0).epsilon(1e-5));
  CHECK(g["optimal_value"].is_null());
  CHECK(!g.contains("policy_usage"));
  const nlohmann::json& reuse1 = summary["groups"][5];  // task 1, reuse
  CHECK(reuse1["part"] == "reuse");
  CHECK(reuse1["task"] == 1);
  CHECK(reuse1["optimal_value"] == 5.0);
  CHECK(reuse1["final_concrete_value"]["mean"] == 1.5);
  CHECK(reuse1["policy_usage"]["all"]["past"] == 0.25);
  CHECK(reuse1["policy_usage"]["all"]["concrete"] == 0.75);
  CHECK(summary["transfer"][0]["share"] == nlohmann::json({{0.0, 0.5}, {0.25, 0.0}}));
  fs::remove_all(l.dir);
}

TEST_CASE("a window of 0 is refused before anything is written", "[report]") {
  const Loaded l = load("report-window");
  rmdp::experiment::ReportSettings settings;
  settings.out = l.dir / "report";
  settings.windows = {5, 0};
  CHECK_THROWS_AS(rmdp::experiment::write_report(l.study, settings), rmdp::SettingsError);
  CHECK(!fs::exists(settings.out));
  fs::remove_all(l.dir);
}

TEST_CASE("the figure scripts equal the golden ones", "[report]") {
  const Loaded l = load("report-scripts");
  const auto groups = rmdp::experiment::group_runs(l.study);
  const auto curves = rmdp::experiment::all_curves(groups, {1, 3});
  const auto matrices = rmdp::experiment::transfer_matrices(l.study, groups);
  const auto scripts = rmdp::experiment::figure_scripts(curves, matrices, 3);
  std::vector<std::string> names;
  for (const auto& s : scripts) names.push_back(s.name);
  CHECK(names == std::vector<std::string>{"learning_grid_task0", "learning_grid_task1",
                                          "values_grid_task1", "learning_grid_all",
                                          "values_grid_all", "usage_reuse_grid_all",
                                          "transfer_reuse"});
  const fs::path golden = fs::path(RMDP_SOURCE_DIR) / "tests/5_applications/experiment/data";
  for (const auto& s : scripts) {
    if (s.name != "learning_grid_task0" && s.name != "transfer_reuse") continue;
    const fs::path expect = golden / (s.name + ".gp");
    if (!fs::exists(expect) && std::getenv("RMDP_WRITE_EXPECT"))
      StudyFolder::write_text(expect, s.script);
    INFO(s.name);
    CHECK(s.script == read(expect));
  }
  fs::remove_all(l.dir);
}

TEST_CASE("figures are drawn by gnuplot as SVG and PNG", "[report][gnuplot]") {
  const Loaded l = load("report-figures");
  rmdp::experiment::ReportSettings settings;
  settings.out = l.dir / "report";
  const auto outcome = rmdp::experiment::write_report(l.study, settings);
  CHECK(outcome.figures == 7);
  const std::string svg = read(settings.out / "figures" / "transfer_reuse.svg");
  CHECK(svg.find("<svg") != std::string::npos);
  const std::string png = read(settings.out / "figures" / "learning_grid_all.png");
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  for (const auto& entry : fs::directory_iterator(settings.out / "figures"))
    CHECK(entry.path().filename().string().find(".rmdp.tmp-") == std::string::npos);
  fs::remove_all(l.dir);
}

TEST_CASE("without gnuplot the tables are written, then MissingGnuplot", "[report][gnuplot]") {
  const Loaded l = load("report-no-gnuplot");
  rmdp::experiment::ReportSettings settings;
  settings.out = l.dir / "report";
  settings.gnuplot = "rmdp-no-such-gnuplot";
  try {
    rmdp::experiment::write_report(l.study, settings);
    FAIL("no MissingGnuplot");
  } catch (const rmdp::experiment::MissingGnuplot& e) {
    CHECK(std::string(e.what()).find("gnuplot (\"rmdp-no-such-gnuplot\") cannot be run") == 0);
  }
  CHECK(fs::exists(settings.out / "runs.csv"));
  CHECK(fs::exists(settings.out / "curves.csv"));
  CHECK(fs::exists(settings.out / "summary.json"));
  CHECK(!fs::exists(settings.out / "figures"));
  fs::remove_all(l.dir);
}
