// `rmdp report DIR [-o DIR/report] [--window W]... [--no-figures] [--gnuplot PROGRAM]`: the
// tidy CSV, curves with 95% CIs, summary and figures of a study's output folder (docs/cli.md).

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "removed_flags.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "rmdp/5_applications/experiment/report.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace rmdp::cli {
namespace {

struct ReportCommandOptions {
  std::string dir;
  std::string output;  ///< empty: DIR/report
  std::vector<std::size_t> windows;
  bool no_figures = false;
  std::string gnuplot = "gnuplot";
};

// The runs that are not there yet, so that a partial report is never mistaken for the study's.
void warn_missing(const experiment::StoredStudy& study) {
  if (!study.missing.empty()) {
    std::cerr << "rmdp report: warning: " << study.missing.size() << " of "
              << study.missing.size() + study.runs.size()
              << " runs of the study are missing (listed in summary.json); reporting the "
              << study.runs.size() << " that are there\n";
    for (std::size_t i = 0; i < study.missing.size() && i < 5; ++i) {
      const experiment::StoredStudy::Missing& m = study.missing[i];
      std::cerr << "  missing: run " << m.run << " of part " << m.part << " on task " << m.task
                << " (runs/" << m.id << ")\n";
    }
    if (study.missing.size() > 5) std::cerr << "  ...\n";
  }
  if (study.ignored_folders > 0)
    std::cerr << "rmdp report: warning: " << study.ignored_folders
              << " folder(s) in runs/ are not runs of this study and were ignored\n";
}

int run_report(const ReportCommandOptions& o) {
  try {
    // A folder that is not there is an input that cannot be read (exit 1), named as such.
    std::error_code missing;
    if (!std::filesystem::exists(o.dir, missing))
      throw Error("cannot read the study's folder \"" + o.dir + "\": it does not exist");
    const experiment::StoredStudy study = experiment::load_stored_study(o.dir);
    experiment::ReportSettings settings;
    settings.out = o.output.empty() ? std::filesystem::path(o.dir) / "report"
                                    : std::filesystem::path(o.output);
    if (!o.windows.empty()) settings.windows = o.windows;
    settings.figures = !o.no_figures;
    settings.gnuplot = o.gnuplot;
    warn_missing(study);
    // A study's folder may be read-only (shared results): say how to write the report elsewhere.
    std::error_code unwritable;
    std::filesystem::create_directories(settings.out, unwritable);
    if (unwritable && o.output.empty()) {
      std::cerr << "rmdp: error: cannot create the report's folder \"" << settings.out.string()
                << "\": " << unwritable.message() << "; write it elsewhere with -o DIR\n";
      return exit_error;
    }
    experiment::ReportOutcome outcome;
    try {
      outcome = experiment::write_report(study, settings);
    } catch (const experiment::MissingGnuplot& e) {
      std::cerr << "rmdp: error: " << e.what() << "; or pass --no-figures\n";
      return exit_error;
    }
    std::cout << "report of study " << study.name << ": " << study.runs.size()
              << (study.runs.size() == 1 ? " run" : " runs");
    if (!study.missing.empty()) std::cout << " (" << study.missing.size() << " missing)";
    std::cout << ", " << outcome.figures << (outcome.figures == 1 ? " figure" : " figures")
              << "\n  wrote " << (settings.out / "runs.csv").string()
              << ", curves.csv, transfer.csv, summary.json";
    if (settings.figures) std::cout << " and figures/";
    std::cout << "\n";
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_report_command(CLI::App& parent) {
  auto o = std::make_shared<ReportCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "report", "Tidy CSV, curves with 95% CIs, a summary and figures of a study's output folder");
  app->add_option("DIR", o->dir, "The study's output folder (rmdp run -o)")
      ->required()
      ->check(non_empty_path());
  app->add_option("-o,--output", o->output,
                  "Write the report into this folder (default DIR/report)")
      ->type_name("DIR")
      ->check(non_empty_path());
  add_removed_flag(*app, "--out", "-o/--output");
  app->add_option("--window", o->windows,
                  "Smoothing window W of the per-episode curves, in episodes; repeatable; the "
                  "figures use the largest (default 10; 1 = none is always written)")
      ->type_name("W")
      ->allow_extra_args(false)
      ->check(count_in(1));
  CLI::Option* no_figures =
      app->add_flag("--no-figures", o->no_figures,
                    "Write the tables and summary.json only; gnuplot is not needed");
  app->add_option("--gnuplot", o->gnuplot, "The gnuplot program (default: gnuplot on PATH)")
      ->type_name("PROGRAM")
      ->check(non_empty_path())
      ->excludes(no_figures);
  app->footer(
      "Runs of the study that are not finished yet are reported as missing (a warning, and in "
      "summary.json); the report covers the others. Exit status: 0 when the report is written, "
      "1 on an error (not a study's folder, a damaged file, gnuplot missing after the tables are "
      "written), 2 on a bad command line. See docs/experiments.md, \"The report\".");
  return {app, [o] { return run_report(*o); }};
}

}  // namespace rmdp::cli
