// The report written into its folder: tables, summary against hand computations, missing runs,
// windows, figures drawn by gnuplot, and a missing gnuplot.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "rmdp/5_applications/experiment/report.hpp"

#include "report_fixture.hpp"

namespace fs = std::filesystem;
using namespace rmdp::test;

TEST_CASE("the report writes its tables and summary, with the missing runs", "[report]") {
  const Loaded l = load("report-write");
  rmdp::experiment::ReportSettings settings;
  settings.out = l.dir / "report";
  settings.windows = {3};
  settings.figures = false;
  const auto outcome = rmdp::experiment::write_report(l.study, settings);
  CHECK(outcome.files ==
        std::vector<fs::path>{settings.out / "runs.csv", settings.out / "curves.csv",
                              settings.out / "transfer.csv", settings.out / "summary.json"});
  CHECK(!fs::exists(settings.out / "figures"));
  const nlohmann::json summary = nlohmann::json::parse(read(settings.out / "summary.json"));
  CHECK(summary["format"] == "rmdp-report");
  CHECK(summary["format_version"] == 2);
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
  // A target's own task under leave-one-out has no source: null, not 0.
  CHECK(summary["transfer"][0]["share"] == nlohmann::json::parse("[[null, 0.5], [0.25, null]]"));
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

TEST_CASE("figures are drawn by gnuplot as SVG and PNG", "[report][gnuplot]") {
  const Loaded l = load("report-figures");
  rmdp::experiment::ReportSettings settings;
  settings.out = l.dir / "report";
  // An earlier report's figure that this one does not draw goes; other files stay.
  fs::create_directories(settings.out / "figures");
  StudyFolder::write_text(settings.out / "figures" / "learning_gone_task9.png", "old");
  StudyFolder::write_text(settings.out / "figures" / "learning_gone_task9.gp", "old");
  StudyFolder::write_text(settings.out / "figures" / "notes.txt", "mine");
  const auto outcome = rmdp::experiment::write_report(l.study, settings);
  CHECK(outcome.figures == 7);
  CHECK(!fs::exists(settings.out / "figures" / "learning_gone_task9.png"));
  CHECK(!fs::exists(settings.out / "figures" / "learning_gone_task9.gp"));
  CHECK(fs::exists(settings.out / "figures" / "notes.txt"));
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

TEST_CASE("a study without a finished run reports its missing runs and draws nothing", "[report]") {
  const fs::path dir = scratch_folder("report-empty");
  StudyFolder s = report_study();
  for (FolderRun& r : s.runs) r.written = false;
  s.write(dir);
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  rmdp::experiment::ReportSettings settings;
  settings.out = dir / "report";
  settings.gnuplot = "rmdp-no-such-gnuplot";  // not needed: there is nothing to draw
  const auto outcome = rmdp::experiment::write_report(study, settings);
  CHECK(outcome.figures == 0);
  CHECK(lines_of(read(settings.out / "runs.csv")).size() == 1);
  const nlohmann::json summary = nlohmann::json::parse(read(settings.out / "summary.json"));
  CHECK(summary["runs"]["missing"] == 8);
  CHECK(summary["groups"].empty());
  fs::remove_all(dir);
}
