#include "rmdp/5_applications/experiment/report.hpp"

#include <algorithm>
#include <ostream>
#include <system_error>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/curves.hpp"
#include "rmdp/5_applications/experiment/figures.hpp"
#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "rmdp/5_applications/experiment/report_groups.hpp"
#include "rmdp/5_applications/experiment/report_summary.hpp"
#include "rmdp/5_applications/experiment/tidy_csv.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

namespace rmdp::experiment {

namespace fs = std::filesystem;

std::vector<std::size_t> report_windows(const ReportSettings& settings) {
  std::vector<std::size_t> windows{1};
  for (std::size_t w : settings.windows) {
    if (w == 0) throw SettingsError("ReportSettings::windows", "must each be at least 1, got 0");
    windows.push_back(w);
  }
  std::sort(windows.begin(), windows.end());
  windows.erase(std::unique(windows.begin(), windows.end()), windows.end());
  return windows;
}

namespace {

void create_folder(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw Error("cannot create the folder \"" + dir.string() + "\": " + error.message());
}

// Figures of an earlier report that this one does not draw (a study started anew with
// other runs, other ReportSettings::windows): left there, they would pass for this report's. Only
// figure files go.
void remove_stale_figures(const fs::path& dir, const std::vector<FigureScript>& scripts) {
  std::error_code error;
  std::vector<fs::path> stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const fs::path& file = entry.path();
    const std::string extension = file.extension().string();
    if (extension != ".gp" && extension != ".svg" && extension != ".png" && extension != ".pdf")
      continue;
    const std::string stem = file.stem().string();
    if (std::none_of(scripts.begin(), scripts.end(),
                     [&](const FigureScript& f) { return f.name == stem; }))
      stale.push_back(file);
  }
  for (const fs::path& file : stale) fs::remove(file, error);
}

void draw_figures(const std::vector<FigureScript>& scripts, const ReportSettings& settings,
                  ReportOutcome& outcome) {
  if (scripts.empty()) return;  // no finished run yet: nothing to draw, gnuplot not needed
  if (!gnuplot_available(settings.gnuplot))
    throw MissingGnuplot("gnuplot (\"" + settings.gnuplot +
                         "\") cannot be run, so no figure was drawn (the tables are written); "
                         "install it (Debian: apt-get install gnuplot-nox, see "
                         "scripts/packages.txt)");
  const fs::path dir = settings.out / "figures";
  create_folder(dir);
  for (const FigureScript& figure : scripts) {
    const fs::path script = dir / (figure.name + ".gp");
    write_file_atomically(script, [&](std::ostream& out) { out << figure.script; });
    outcome.files.push_back(script);
    for (const char* format : {"svg", "png", "pdf"}) {
      const fs::path picture = dir / (figure.name + "." + format);
      draw_gnuplot_figure(settings.gnuplot, script, format, "", picture);
      outcome.files.push_back(picture);
    }
    ++outcome.figures;
  }
  remove_stale_figures(dir, scripts);
}

}  // namespace

ReportOutcome write_report(const StoredStudy& study, const ReportSettings& settings) {
  if (settings.out.empty()) throw SettingsError("ReportSettings::out", "must not be empty");
  const std::vector<std::size_t> windows = report_windows(settings);
  const std::vector<RunGroup> groups = group_runs(study);
  const std::vector<Curve> curves = all_curves(groups, windows);
  const std::vector<TransferMatrix> matrices = transfer_matrices(study, groups);
  create_folder(settings.out);
  ReportOutcome outcome;
  auto write = [&](const fs::path& file, const FileWriter& writer) {
    write_file_atomically(file, writer);
    outcome.files.push_back(file);
  };
  write(settings.out / "runs.csv", [&](std::ostream& out) { write_runs_csv(out, study); });
  write(settings.out / "curves.csv",
        [&](std::ostream& out) { write_curves_csv(out, study, curves); });
  write(settings.out / "transfer.csv",
        [&](std::ostream& out) { write_transfer_csv(out, study, matrices); });
  const std::string summary = report_summary_json(study, groups, matrices, windows);
  write(settings.out / "summary.json", [&](std::ostream& out) { out << summary; });
  if (settings.figures)
    draw_figures(figure_scripts(curves, matrices, windows.back()), settings, outcome);
  return outcome;
}

}  // namespace rmdp::experiment
