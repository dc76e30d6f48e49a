#include "rmdp/5_applications/experiment/figures.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "rmdp/5_applications/experiment/tidy_csv.hpp"

namespace rmdp::experiment {

namespace {

// Okabe-Ito colours, distinguishable with colour-blindness; dash types tell lines apart beyond.
constexpr const char* colors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                  "#E69F00", "#56B4E9", "#F0E442", "#000000"};
constexpr std::size_t num_colors = sizeof colors / sizeof colors[0];

// A curve to draw, with its key title.
struct Line {
  const Curve* curve;
  std::string title;
};

// Where the key goes: right of the plot while its titles are short; below it, in as many columns
// as fit, once they are long (a swept list-valued parameter), so that the plot keeps its width.
// The figure grows by the key's rows.
struct KeyPlacement {
  std::string command;
  std::size_t height = 480;
};

KeyPlacement key_placement(const std::vector<std::string>& titles) {
  constexpr std::size_t longest_beside = 28, chars_per_line = 100;
  std::size_t longest = 0;
  for (const std::string& t : titles) longest = std::max(longest, t.size());
  if (longest <= longest_beside) return {"set key outside right top box opaque\n", 480};
  const std::size_t columns = std::max<std::size_t>(1, chars_per_line / (longest + 8));
  const std::size_t rows = (titles.size() + columns - 1) / columns;
  // The bottom margin leaves room for the tic labels and the x label above the key.
  return {"set key outside center bottom horizontal box opaque maxcols " + std::to_string(columns) +
              "\nset bmargin " + std::to_string(rows + 5) + "\n",
          480 + 18 * rows};
}

KeyPlacement key_placement(const std::vector<Line>& lines, bool optimal = false) {
  std::vector<std::string> titles;
  for (const Line& line : lines) titles.push_back(line.title);
  if (optimal) titles.push_back("V* (optimal)");
  return key_placement(titles);
}

// The PDF's height in inches for an SVG of 800 x `height` pixels: the same proportions, 7 inches
// wide.
std::string print_height(std::size_t height) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", 7.0 * static_cast<double>(height) / 800.0);
  return text;
}

// The title's second line says what the figure is of, so that the first stays short enough to fit.
std::string header(const std::string& name, const std::string& title, const std::string& of,
                   std::size_t height = 480) {
  std::ostringstream s;
  s << "# " << name << ": drawn by rmdp report. Redraw with\n"
    << "#   gnuplot -e \"format='svg'\" " << name << ".gp > " << name << ".svg\n"
    << "# (or format='png', format='pdf')\n"
    << "if (!exists(\"format\")) format = 'svg'\n"
    // SVG for the screen; PNG at twice its size, fonts and lines scaled alike; PDF as vector
    // graphics 7 inches wide (the text width of a two-column paper), fonts in print sizes.
    << "if (format eq 'svg') {\n"
    << "  set terminal svg size 800," << height
    << " dynamic noenhanced font 'Helvetica,12' background '#ffffff'\n"
    << "} else {\n"
    << "  if (format eq 'pdf') {\n"
    << "    set terminal pdfcairo size 7in," << print_height(height)
    << "in noenhanced font 'Helvetica,8' background '#ffffff'\n"
    << "  } else {\n"
    << "    set terminal pngcairo size 1600," << 2 * height
    << " noenhanced font 'Helvetica,20' linewidth 2 background '#ffffff'\n"
    << "  }\n"
    << "}\n"
    << "if (exists(\"output\")) set output output\n"
    << "set grid lc rgb '#dddddd'\n"
    << "set border lc rgb '#444444'\n"
    << "set title " << gnuplot_string(title) << " . \"\\n\" . " << gnuplot_string(of) << "\n";
  return s.str();
}

// Data blocks of the lines (episode 1-based, mean, mean - ci95, mean + ci95) and the plot command
// drawing each as a band and a line.
std::string plot_lines(const std::vector<Line>& lines, const std::string& extra) {
  std::ostringstream s;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    s << "$line" << i + 1 << " << EOD\n";
    const Curve& c = *lines[i].curve;
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      const Estimate& e = c.points[k];
      if (std::isnan(e.mean)) continue;
      const double half = std::isnan(e.ci95) ? 0.0 : e.ci95;
      s << c.episodes[k] + 1 << ' ' << csv_number(e.mean) << ' ' << csv_number(e.mean - half) << ' '
        << csv_number(e.mean + half) << '\n';
    }
    s << "EOD\n";
  }
  s << "plot";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string color = gnuplot_string(colors[i % num_colors]);
    const std::size_t dash = 1 + i / num_colors;
    s << (i == 0 ? " " : ", \\\n     ") << "$line" << i + 1
      << " using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb " << color
      << " notitle, \\\n     $line" << i + 1 << " using 1:2 with lines lw 2 dt " << dash
      << " lc rgb " << color << " title " << gnuplot_string(lines[i].title);
  }
  return s.str() + extra + "\n";
}

std::string line_title(const RunGroup& g) {
  return g.part->name + (g.swept.empty() ? "" : " " + assignments_label(g.swept));
}

std::string where(const RunGroup& g) {
  return g.domain + ", " + (g.task ? "task " + std::to_string(*g.task) : "all tasks");
}

std::string key_stem(const RunGroup& g) {
  return file_stem(g.domain) + "_" + (g.task ? "task" + std::to_string(*g.task) : "all");
}

std::string part_stem(const StudyPart& part, std::size_t point) {
  return file_stem(part.name) + (part.swept.empty() ? "" : "_p" + std::to_string(point));
}

bool same_key(const RunGroup& a, const RunGroup& b) {
  return a.domain == b.domain && a.task == b.task;
}

std::string smoothing(std::size_t window) {
  return window > 1 ? ", " + std::to_string(window) + "-episode moving average" : "";
}

FigureScript learning_figure(const std::vector<Line>& lines, std::size_t window) {
  const RunGroup& g = *lines.front().curve->group;
  const std::string name = "learning_" + key_stem(g);
  const KeyPlacement key = key_placement(lines);
  return {name,
          header(name, "Discounted return per episode" + smoothing(window) + ", mean and 95% CI",
                 where(g), key.height) +
              "set xlabel 'episode'\nset ylabel 'discounted return'\n" + key.command +
              plot_lines(lines, "")};
}

FigureScript values_figure(const std::vector<Line>& lines) {
  const RunGroup& g = *lines.front().curve->group;
  const std::string name = "values_" + key_stem(g);
  std::vector<double> optimal;
  for (const Line& line : lines)
    for (const StoredRun* run : line.curve->group->runs)
      if (run->optimal_value) optimal.push_back(*run->optimal_value);
  std::string extra;
  if (!optimal.empty())
    extra = ", \\\n     " + csv_number(estimate(optimal).mean) +
            " with lines dt 2 lw 1.5 lc rgb '#000000' title 'V* (optimal)'";
  const KeyPlacement key = key_placement(lines, !optimal.empty());
  return {name, header(name, "Value of the greedy policy, mean and 95% CI", where(g), key.height) +
                    "set xlabel 'episode'\nset ylabel 'V'\n" + key.command +
                    plot_lines(lines, extra)};
}

FigureScript usage_figure(const std::vector<Line>& lines, std::size_t window) {
  const RunGroup& g = *lines.front().curve->group;
  const std::string name = "usage_" + part_stem(*g.part, g.point) + "_" + key_stem(g);
  const KeyPlacement key = key_placement(lines);
  return {name, header(name, "Policy followed by " + line_title(g) + smoothing(window), where(g),
                       key.height) +
                    "set xlabel 'episode'\nset ylabel 'share of runs'\nset yrange [0:1]\n" +
                    key.command + plot_lines(lines, "")};
}

// A share as the heat map prints it, quoted as a data column.
std::string two_digits(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "\"%.2f\"", share);
  return text;
}

FigureScript transfer_figure(const TransferMatrix& m) {
  const std::string name = "transfer_" + part_stem(*m.part, m.point);
  std::ostringstream s;
  s << header(name, "Share of the episodes following the past policy of each source task",
              m.part->name + (m.swept.empty() ? "" : " " + assignments_label(m.swept)));
  auto tics = [](const char* axis, const std::vector<std::string>& labels) {
    std::ostringstream t;
    t << "set " << axis << " (";
    for (std::size_t i = 0; i < labels.size(); ++i)
      t << (i ? ", " : "") << gnuplot_string(labels[i]) << ' ' << i;
    t << ")\n";
    return t.str();
  };
  std::vector<std::string> sources, targets;
  for (const TransferMatrix::Source& source : m.sources) sources.push_back(source.label);
  for (std::size_t t : m.targets) {
    const auto it = std::find_if(m.sources.begin(), m.sources.end(), [&](const auto& source) {
      return source.results.empty() && source.task == t;
    });
    targets.push_back(it != m.sources.end() ? it->label : "task " + std::to_string(t));
  }
  s << "set xlabel 'source task'\nset ylabel 'target task'\n"
    << tics("xtics", sources) << tics("ytics", targets) << "set xtics rotate by -30\n"
    << "set xrange [-0.5:" << sources.size() << "-0.5]\n"
    << "set yrange [" << targets.size() << "-0.5:-0.5]\n"
    << "set cbrange [0:*]\nset cblabel 'share of the target''s episodes'\n"
    << "set palette defined (0 '#ffffff', 1 '#0072B2')\nunset grid\n"
    << "set key outside bottom center horizontal noautotitle\n";
  // Cells without a source (a target's own task under leave-one-out) are grey and say so: a
  // measured share of 0 and no policy to choose must not look alike.
  std::ostringstream matrix, labels, missing;
  for (std::size_t y = 0; y < m.targets.size(); ++y)
    for (std::size_t x = 0; x < m.sources.size(); ++x) {
      const bool has = m.has_source[y][x];
      matrix << x << ' ' << y << ' ' << csv_number(has ? m.share[y][x] : 0.0) << '\n';
      labels << x << ' ' << y << ' ' << (has ? two_digits(m.share[y][x]) : "\"no source\"") << '\n';
      if (!has) missing << x << ' ' << y << '\n';
    }
  s << "$matrix << EOD\n" << matrix.str() << "EOD\n$labels << EOD\n" << labels.str() << "EOD\n";
  const bool any_missing = !missing.str().empty();
  if (any_missing) s << "$nosource << EOD\n" << missing.str() << "EOD\n";
  s << "plot $matrix using 1:2:3 with image notitle, \\\n";
  if (any_missing)
    s << "     $nosource using 1:2:(0.5):(0.5) with boxxy fs solid 1.0 noborder lc rgb '#bbbbbb' "
         "title 'no source: no past policy of this task for this target', \\\n";
  s << "     $labels using 1:2:3 with labels notitle\n";
  return {name, s.str()};
}

}  // namespace

std::string file_stem(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return out;
}

std::vector<FigureScript> figure_scripts(const std::vector<Curve>& curves,
                                         const std::vector<TransferMatrix>& matrices,
                                         std::size_t window) {
  std::vector<FigureScript> out;
  // Curves come grouped by group, and groups of one task (or domain) are contiguous.
  for (std::size_t first = 0; first < curves.size();) {
    std::size_t last = first;
    while (last < curves.size() && same_key(*curves[last].group, *curves[first].group)) ++last;
    std::vector<Line> learning, values;
    for (std::size_t i = first; i < last; ++i) {
      const Curve& c = curves[i];
      if (c.measure == Measure::discounted_return && c.window == window)
        learning.push_back({&c, line_title(*c.group)});
      if (c.measure == Measure::concrete_value || c.measure == Measure::abstract_value)
        values.push_back(
            {&c, line_title(*c.group) +
                     (c.measure == Measure::concrete_value ? " (concrete)" : " (abstract)")});
    }
    if (!learning.empty()) out.push_back(learning_figure(learning, window));
    if (!values.empty()) out.push_back(values_figure(values));
    first = last;
  }
  // Policy usage over a domain's tasks together, or of the one task of a domain that has one.
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const RunGroup& g = *curves[i].group;
    if (curves[i].measure != Measure::policy_concrete || curves[i].window != window) continue;
    const bool pooled = std::any_of(curves.begin(), curves.end(), [&](const Curve& c) {
      return c.group->domain == g.domain && !c.group->task;
    });
    if (g.task && pooled) continue;
    std::vector<Line> lines;
    for (const Curve& c : curves)
      if (c.group == &g && c.window == window &&
          (c.measure == Measure::policy_concrete || c.measure == Measure::policy_abstract ||
           c.measure == Measure::policy_past))
        lines.push_back({&c, c.measure == Measure::policy_concrete   ? "concrete"
                             : c.measure == Measure::policy_abstract ? "abstract"
                                                                     : "past"});
    out.push_back(usage_figure(lines, window));
  }
  for (const TransferMatrix& m : matrices) out.push_back(transfer_figure(m));
  return out;
}

}  // namespace rmdp::experiment
