// The paper's claims checked on the navigation study (docs/reproduction.md): reads the output
// folder that `rmdp run examples/navigation/navigation.toml` wrote and writes, into -o (default
// DIR/claims), the curves of Figures 1, 3 and 4 as tidy CSV (mean and 95% confidence half-width,
// Student's t, over tasks x runs), report.txt, summary.json, fragments.md (the docs' tables), the
// figures (gnuplot: SVG, PNG and PDF) and the map of the greedy policy learned by S2L-RL with
// reuse, each file atomically. A study of several variants (navigation_variants.hpp) gets those
// per variant in -o/<label>/, and variants.csv, report.txt, summary.json and fragments.md of all
// of them side by side in -o.
//
//   rmdp_navigation_claims DIR [-o DIR/claims] [--window 10] [--require CLAIM]... [--no-plots]
//                          [--variant LABEL]
//
// Output is a deterministic function of the study folder and the flags, except the times.
// Exit status, as rmdp's (docs/cli.md): 0; 1 on an error (including a missing gnuplot, after the
// CSVs are written; --no-plots skips the figures); 2 on a bad command line; 4 when a claim named
// by --require is not reproduced.

#include <charconv>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "flag_checks.hpp"
#include "navigation_analysis.hpp"
#include "navigation_fragments.hpp"
#include "navigation_overview.hpp"
#include "navigation_study.hpp"
#include "removed_flags.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"
#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "rmdp/5_applications/navigation/arrows.hpp"
#include "rmdp/5_applications/navigation/grid_map.hpp"
#include "rmdp/5_applications/navigation/render.hpp"
#include "shipped_data.hpp"

namespace {

namespace fs = std::filesystem;
using namespace navigation_claims;

/// The exit status when a claim named by --require is not reproduced: apart from errors (1) and
/// bad command lines (2), so that a script can tell a failed reproduction from a mistyped flag.
constexpr int exit_claim_not_reproduced = 4;

// The gnuplot scripts: the installed ones of the program's shipped data when it has them (an
// installed rmdp_navigation_claims), else the source tree's.
std::string default_plot_scripts() {
  if (const std::optional<fs::path> data = rmdp::cli::shipped_data_dir()) {
    const fs::path installed = *data / "examples" / "navigation";
    std::error_code ec;
    if (fs::is_regular_file(installed / "figure1.gp", ec)) return installed.string();
  }
  return RMDP_NAVIGATION_PLOT_SCRIPTS;
}

struct Options {
  std::string study;
  std::string out;     // default: study/claims
  std::string domain;  // default: the study's
  std::size_t window = 10;
  std::string plot_scripts = default_plot_scripts();
  std::string gnuplot = "gnuplot";
  bool no_plots = false;
  std::vector<std::string> require;
  std::string variant;  // default: every variant
  std::string command_line;
};

void write_text(const fs::path& file, const std::string& text) {
  rmdp::write_file_atomically(file, [&](std::ostream& out) { out << text; });
}

// figure<name>.gp draws DATA in FORMAT (svg | png | pdf) to its standard output, which the shared
// gnuplot helper writes to the figure's file atomically: a figure is never half-written.
std::vector<std::string> draw_figures(const Options& o, const fs::path& out_dir,
                                      const std::string& subtitle) {
  if (!rmdp::experiment::gnuplot_available(o.gnuplot))
    throw rmdp::experiment::MissingGnuplot(
        "gnuplot (\"" + o.gnuplot +
        "\") cannot be run; install it (Debian: apt-get install gnuplot-nox, see "
        "scripts/packages.txt) or pass --no-plots");
  struct Figure {
    const char* script;
    const char* data;
    const char* name;
  };
  const Figure figures[] = {{"figure1.gp", "figure1.csv", "figure1"},
                            {"figure3_return.gp", "figure3.csv", "figure3_return"},
                            {"figure3_cumulative.gp", "figure3.csv", "figure3_cumulative"},
                            {"figure4.gp", "figure4.csv", "figure4"}};
  using rmdp::experiment::gnuplot_string;
  const std::string variables = "window=" + std::to_string(o.window) +
                                "; subtitle=" + gnuplot_string(subtitle) + "; set loadpath " +
                                gnuplot_string(o.plot_scripts);
  std::vector<std::string> written;
  for (const Figure& f : figures) {
    for (const char* format : {"svg", "png", "pdf"}) {
      const fs::path target = out_dir / (std::string(f.name) + "." + format);
      rmdp::experiment::draw_gnuplot_figure(
          o.gnuplot, fs::path(o.plot_scripts) / f.script, format,
          "data=" + gnuplot_string((out_dir / f.data).string()) + "; " + variables, target);
      written.push_back(target.string());
    }
  }
  return written;
}

// The final concrete Q of a run, from its q.csv ("state,<action>..." and one row per state in
// the model's state order; a state's name may be quoted and hold commas, the values do not).
rmdp::learn::QFunction read_q(const fs::path& file, const rmdp::model::TabularRmdp& model) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw rmdp::Error(file.string() + ": cannot be read");
  rmdp::learn::QFunction q(model.num_states(), model.num_actions());
  std::string line;
  std::getline(in, line);  // header
  std::size_t s = 0;
  for (; std::getline(in, line); ++s) {
    if (s >= model.num_states()) throw rmdp::Error(file.string() + ": more rows than states");
    std::size_t end = line.size();
    for (std::size_t a = model.num_actions(); a-- > 0;) {
      const std::size_t comma = line.rfind(',', end - 1);
      if (comma == std::string::npos || end == 0)
        throw rmdp::Error(file.string() + ":" + std::to_string(s + 2) + ": too few values");
      double value = 0.0;
      const auto [ptr, error] = std::from_chars(line.data() + comma + 1, line.data() + end, value);
      if (error != std::errc() || ptr != line.data() + end)
        throw rmdp::Error(file.string() + ":" + std::to_string(s + 2) + ": not a number");
      q(static_cast<rmdp::StateId>(s), static_cast<rmdp::ActionId>(a)) = value;
      end = comma;
    }
  }
  if (s != model.num_states()) throw rmdp::Error(file.string() + ": fewer rows than states");
  return q;
}

// The map of the first task with the greedy concrete policy learned by S2L-RL with reuse in its
// first run, as arrows: ASCII always, PNG and SVG (drawn by --gnuplot) unless --no-plots.
std::vector<std::string> draw_learned_policy(const Options& o, const NavigationStudy& study,
                                             const fs::path& out_dir) {
  const Task& task = *study.tasks.front();
  const rmdp::experiment::StoredRun& run = *study.runs[reuse].front().stored;
  if (!run.has_q)
    throw rmdp::Error(run.folder.string() + ": no q.csv (the s2l_reuse part must save \"q\")");
  const rmdp::model::TabularRmdp& model = task.compiled.model;
  const rmdp::learn::QFunction q = read_q(run.folder / "q.csv", model);
  const rmdp::navigation::GroundPolicy policy =
      rmdp::navigation::ground_policy(model, rmdp::agents::greedy_distribution(model, q));
  const rmdp::navigation::GridMap map =
      rmdp::navigation::load_map(fs::path(study.domain_file).replace_extension(".map"));
  const std::vector<int> cells = rmdp::navigation::cells_of_states(model, map);
  const rmdp::navigation::CellArrows arrows =
      rmdp::navigation::arrows_of(map, model, cells, policy);
  const std::vector<int> goals{std::stoi(task.goal)};
  const std::string stem = "map_policy_goal" + task.goal;
  write_text(out_dir / (stem + ".txt"),
             "greedy concrete policy of S2L-RL with reuse, goal " + task.goal + ", run 1, after " +
                 std::to_string(study.settings.episodes) + " episodes\n" +
                 rmdp::navigation::render_ascii(map, goals, &arrows));
  std::vector<std::string> written{stem + ".txt"};
  if (o.no_plots) return written;
  const std::string title = "goal " + task.goal + ": greedy policy learned by S2L-RL with reuse";
  rmdp::navigation::PictureOptions picture;
  picture.gnuplot = o.gnuplot;
  for (const auto& [format, extension] : {std::pair{rmdp::navigation::ImageFormat::png, ".png"},
                                          std::pair{rmdp::navigation::ImageFormat::svg, ".svg"},
                                          std::pair{rmdp::navigation::ImageFormat::pdf, ".pdf"}}) {
    picture.format = format;
    rmdp::navigation::write_gnuplot_image(map, goals, &arrows, out_dir / (stem + extension), title,
                                          picture);
    written.push_back(stem + extension);
  }
  return written;
}

// Every output of one variant into `out_dir`, summary.json last; the error of the figures, if any.
std::optional<std::string> write_variant(const Options& o, const NavigationStudy& study,
                                         Analysis& an, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  // summary.json is the commit record of the folder: the old one goes before any output of this
  // check replaces another, and the new one is written last, so it only stands next to its own.
  fs::remove(out_dir / "summary.json");
  write_text(out_dir / "figure1.csv", an.figure1);
  write_text(out_dir / "figure3.csv", an.figure3);
  write_text(out_dir / "figure4.csv", an.figure4);

  // Figures of an earlier check in this folder go first: figures never disagree with the CSVs.
  const std::vector<std::string> drawn{"figure1", "figure3_return", "figure3_cumulative", "figure4",
                                       "map_policy_goal" + study.tasks.front()->goal};
  for (const std::string& name : drawn)
    for (const char* format : {".svg", ".png", ".pdf"}) fs::remove(out_dir / (name + format));
  std::vector<std::string> figures;
  std::optional<std::string> plot_error;
  if (o.no_plots) {
    figures = draw_learned_policy(o, study, out_dir);  // the ASCII map only
  } else {
    const std::string subtitle =
        std::to_string(study.tasks.size()) + " tasks × " +
        std::to_string(study.settings.runs_per_task) + " runs, seed " +
        std::to_string(study.settings.seed) +
        (study.num_variants > 1 ? ", " + study.variant.label : std::string());
    try {
      figures = draw_figures(o, out_dir, subtitle);
      const std::vector<std::string> maps = draw_learned_policy(o, study, out_dir);
      figures.insert(figures.end(), maps.begin(), maps.end());
    } catch (const std::exception& e) {
      plot_error = e.what();
    }
  }
  an.summary["figures"] = figures;
  an.summary["variants"] = nlohmann::json::array({variant_entry({&study, &an}, ".")});
  write_text(out_dir / "report.txt", an.report);
  write_text(out_dir / "fragments.md", reproduction_fragments(an));
  write_text(out_dir / "summary.json", an.summary.dump(2) + "\n");
  return plot_error;
}

// --require: every variant's claim; the evidence of each that fails.
bool required_claims_hold(const Options& o, const std::vector<VariantResult>& results) {
  bool failed = false;
  for (const std::string& id : o.require)
    for (const VariantResult& v : results)
      for (const Claim& c : v.analysis->claims)
        if (c.id == id && !c.holds) {
          const std::string where = results.size() > 1 ? " in variant " + v.study->variant.column +
                                                             " " + v.study->variant.label
                                                       : std::string();
          std::fprintf(stderr, "error: required claim %s does not hold%s: %s\n", id.c_str(),
                       where.c_str(), c.evidence.c_str());
          failed = true;
        }
  return !failed;
}

int run(const Options& o) {
  const fs::path out_dir = o.out.empty() ? fs::path(o.study) / "claims" : fs::path(o.out);
  rmdp::cli::check_output_folder_flag("--output", out_dir);
  if (!o.domain.empty()) rmdp::cli::check_input_file_flag("--domain", o.domain);
  const LoadedStudy loaded = load_navigation_study(o.study, o.domain, o.variant);
  std::vector<Analysis> analyses;
  for (const NavigationStudy& study : loaded.variants)
    analyses.push_back(analyse(study, o.window, o.command_line));
  std::vector<VariantResult> results;
  for (std::size_t i = 0; i < analyses.size(); ++i)
    results.push_back({&loaded.variants[i], &analyses[i]});
  fs::create_directories(out_dir);
  fs::remove(out_dir / "summary.json");
  std::optional<std::string> plot_error;
  if (results.size() == 1) {
    Analysis& an = analyses.front();
    fs::remove(out_dir / "variants.csv");  // of an earlier check of several variants
    plot_error = write_variant(o, loaded.variants.front(), an, out_dir);
    std::fputs(an.report.c_str(), stdout);
    std::printf(
        "wrote %s/{figure1,figure3,figure4}.csv, summary.json, report.txt, fragments.md%s\n",
        out_dir.string().c_str(),
        an.summary["figures"].size() > 1 ? " and the figures (SVG, PNG, PDF)" : "");
  } else {
    // The outputs of an earlier check of one variant in this folder would stand for all of them.
    const std::vector<std::string> single{
        "figure1",
        "figure3",
        "figure4",
        "figure3_return",
        "figure3_cumulative",
        "map_policy_goal" + loaded.variants.front().tasks.front()->goal};
    for (const std::string& name : single)
      for (const char* extension : {".csv", ".svg", ".png", ".pdf", ".txt"})
        fs::remove(out_dir / (name + extension));
    for (std::size_t i = 0; i < analyses.size(); ++i) {
      const std::optional<std::string> error = write_variant(
          o, loaded.variants[i], analyses[i], out_dir / loaded.variants[i].variant.label);
      if (error && !plot_error) plot_error = error;
    }
    const std::string report = overview_report(results, o.command_line);
    write_text(out_dir / "variants.csv", variants_csv(results));
    write_text(out_dir / "fragments.md", sensitivity_fragments(results));
    write_text(out_dir / "report.txt", report);
    write_text(out_dir / "summary.json", overview_summary(results, o.command_line).dump(2) + "\n");
    std::fputs(report.c_str(), stdout);
    std::printf(
        "wrote %s/{variants.csv,fragments.md,report.txt,summary.json} and per variant "
        "the outputs of one into %s/<label>/\n",
        out_dir.string().c_str(), out_dir.string().c_str());
  }
  if (plot_error) {
    std::fprintf(stderr, "error: %s (the CSVs, report.txt and summary.json are written)\n",
                 plot_error->c_str());
    return 1;
  }
  return required_claims_hold(o, results) ? 0 : exit_claim_not_reproduced;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Checks the S2L-RL paper's claims (Figures 1, 3 and 4) on the navigation study written by "
      "`rmdp run examples/navigation/navigation.toml` (docs/reproduction.md)."};
  Options o;
  app.add_option("DIR", o.study, "the study's output folder")
      ->required()
      ->check(rmdp::cli::non_empty_path());
  app.add_option("-o,--output", o.out, "output folder (default: DIR/claims)")
      ->check(rmdp::cli::non_empty_path());
  rmdp::cli::add_removed_flag(app, "--out", "-o/--output");
  app.add_option("--domain", o.domain,
                 "the navigation domain file to compile the tasks from (default: the study's)")
      ->check(rmdp::cli::non_empty_path());
  app.add_option("--window", o.window,
                 "centred moving-average window of the smoothed curves (Figures 3 and 4)")
      ->capture_default_str()
      ->check(rmdp::cli::count_in(1, 100'000'000));
  app.add_option("--plot-scripts", o.plot_scripts, "folder of the gnuplot scripts figure*.gp")
      ->capture_default_str();
  app.add_option("--gnuplot", o.gnuplot, "the gnuplot program")->capture_default_str();
  app.add_flag("--no-plots", o.no_plots, "write the CSVs and the report, but draw no figures");
  app.add_option("--require", o.require,
                 "exit with status 4 unless this claim holds in every variant (repeatable)")
      ->check(CLI::IsMember(claim_ids));
  app.add_option("--variant", o.variant,
                 "check only this variant of the study (its label or V1, V2, ...), as a study of "
                 "one variant")
      ->check(rmdp::cli::non_empty_path());
  std::string footer = "Claims:";
  for (const std::string& id : claim_ids) footer += (footer.size() > 7 ? ", " : " ") + id;
  app.footer(footer + ".");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return rmdp::cli::exit_of_parse_error(app, e, "rmdp_navigation_claims");
  }
  for (int i = 0; i < argc; ++i)
    o.command_line += (i ? " " : "") + std::string(i ? argv[i] : "rmdp_navigation_claims");

  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
