#pragma once
// The report of a stored study: tidy CSV of every episode, curves with 95% CIs, a JSON summary and
// gnuplot figures, written into one folder (docs/experiments.md, "The report").

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/stored_study.hpp"

namespace rmdp::experiment {

struct ReportSettings {
  std::filesystem::path out;  ///< the report's folder (created if needed)
  /// Smoothing windows of the per-episode curves besides 1 (none); each at least 1. The figures
  /// draw the largest.
  std::vector<std::size_t> windows{10};
  bool figures = true;              ///< draw figures/ with gnuplot
  std::string gnuplot = "gnuplot";  ///< the program, found on PATH
};

struct ReportOutcome {
  std::vector<std::filesystem::path> files;  ///< every file written, in order
  std::size_t figures = 0;                   ///< figures drawn (each as SVG and PNG)
};

/// The curves' windows: 1 and settings.windows, sorted, without repetitions. Throws SettingsError
/// ("ReportSettings::windows ...") for a window of 0.
std::vector<std::size_t> report_windows(const ReportSettings& settings);

/// Writes out/runs.csv, out/curves.csv, out/summary.json and (settings.figures) out/figures/:
/// NAME.gp, NAME.svg, NAME.png and NAME.pdf per figure; every file atomically. The tables come
/// first: when gnuplot cannot be run they are written and MissingGnuplot is thrown; when gnuplot
/// fails, rmdp::Error names the script. Throws SettingsError for bad settings, before writing
/// anything.
ReportOutcome write_report(const StoredStudy& study, const ReportSettings& settings);

}  // namespace rmdp::experiment
