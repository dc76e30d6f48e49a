// `rmdp abstract FILE [--task NAME=VALUE ...] [--abstract-types T,...] [--leave-out P,...]
// [--semantics variant|core] [--substitution plain|injective] [--action-variables fresh|linked]
// [--verify] [--format text|json|dot] [-o PATH]`: the abstract states and actions of a task
// (Section 3), optionally with the partition verdict; `dot` is the abstract transition graph,
// rendered by graphviz when PATH ends in .svg, .png or .pdf.

#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphviz.hpp>
#include <nlohmann/json.hpp>

#include "abstraction_options.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "report_error.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/numbering.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"
#include "rmdp/5_applications/experiment/graphviz.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

struct AbstractCommandOptions {
  TaskOptions task;
  AbstractionOptions abstraction;
  bool verify = false;
  std::string format;  ///< empty: text, or dot for a picture
  std::string output;
};

void write_text(std::ostream& out, const abstraction::Abstraction& a,
                const abstraction::PartitionReport* report) {
  const model::TabularRmdp& m = a.model();
  for (abstraction::AbstractStateId sigma = 0; sigma < a.num_abstract_states(); ++sigma) {
    const auto members = a.members(sigma);
    out << abstraction::sigma_label(sigma) << " = " << a.state_name(sigma)
        << "\n  |S_σ| = " << members.size() << ":";
    for (StateId s : members) out << " " << s;
    out << "\n  abstract actions:";
    for (abstraction::AbstractActionId alpha : a.abstract_actions(sigma))
      out << " " << a.action_name(alpha);
    out << "\n";
  }
  // Linked α are σ-relative: the per-σ lists above are their meaning, A_ab only collects the names.
  if (a.linked())
    out << "action variables linked: an α's variables are those of the σ it is listed under\n";
  out << "A_ab:";
  for (abstraction::AbstractActionId alpha = 0; alpha < a.num_abstract_actions(); ++alpha)
    out << " " << a.action_name(alpha) << " (|A_α| = " << a.ground_actions(alpha).size() << ")";
  out << "\n|S| = " << m.num_states() << ", |S_ab| = " << a.num_abstract_states()
      << ", |A| = " << m.num_actions() << ", |A_ab| = " << a.num_abstract_actions()
      << ", mean abstract actions per σ = " << a.mean_abstract_actions() << "\nsemantics "
      << abstraction::to_string(a.settings().semantics) << ", action variables "
      << abstraction::to_string(a.settings().action_variables) << "\n";
  if (report)
    out << "verification (" << abstraction::to_string(report->substitution)
        << " substitution): " << describe(*report, a) << "\n";
}

void write_json(std::ostream& out, const abstraction::Abstraction& a,
                const abstraction::PartitionReport* report) {
  nlohmann::ordered_json j;
  j["format"] = "rmdp-abstraction";
  j["format_version"] = 2;
  j["semantics"] = abstraction::to_string(a.settings().semantics);
  j["substitution"] = abstraction::to_string(a.settings().substitution);
  j["action_variables"] = abstraction::to_string(a.settings().action_variables);
  j["states"] = a.num_states();
  j["abstract_states"] = nlohmann::ordered_json::array();
  for (abstraction::AbstractStateId sigma = 0; sigma < a.num_abstract_states(); ++sigma) {
    nlohmann::ordered_json x;
    x["sigma"] = abstraction::display_number(sigma);
    x["name"] = a.state_name(sigma);
    const auto members = a.members(sigma);
    x["members"] = std::vector<StateId>(members.begin(), members.end());
    nlohmann::ordered_json actions = nlohmann::ordered_json::array();
    for (abstraction::AbstractActionId alpha : a.abstract_actions(sigma))
      actions.push_back(a.action_name(alpha));
    x["abstract_actions"] = actions;
    j["abstract_states"].push_back(x);
  }
  j["abstract_actions"] = nlohmann::ordered_json::array();
  for (abstraction::AbstractActionId alpha = 0; alpha < a.num_abstract_actions(); ++alpha) {
    const auto ground = a.ground_actions(alpha);
    j["abstract_actions"].push_back(
        {{"alpha", abstraction::display_number(alpha)},
         {"name", a.action_name(alpha)},
         {"ground_actions", std::vector<ActionId>(ground.begin(), ground.end())}});
  }
  std::vector<std::size_t> state_map;
  state_map.reserve(a.num_states());
  for (const abstraction::AbstractStateId sigma : a.state_map())
    state_map.push_back(abstraction::display_number(sigma));
  j["state_map"] = state_map;
  j["mean_abstract_actions"] = a.mean_abstract_actions();
  if (report) {
    j["verification"] = {{"partition", report->is_partition()},
                         {"covers", report->covers()},
                         {"disjoint", report->disjoint()},
                         {"non_empty", report->non_empty()},
                         {"counterexample", report->counterexample}};
  }
  out << j.dump(2) << "\n";
}

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost.Graph's edge iterator (boost::optional)
// when write_graphviz is inlined here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The abstract transition graph: an edge sigma -> sigma' labelled alpha when some s in S_sigma
// reaches some s' in S_sigma' under a ground action of A_alpha.
void write_dot(std::ostream& out, const abstraction::Abstraction& a) {
  const model::TabularRmdp& m = a.model();
  std::map<std::pair<std::size_t, std::size_t>, std::set<std::string>> labels;
  for (StateId s = 0; s < m.num_states(); ++s) {
    if (m.is_terminal(s)) continue;
    // By pair, so that linked α (which depend on s) label the edges of their own σ.
    for (std::size_t pair = m.pair_begin(s); pair < m.pair_begin(s) + m.allowed_actions(s).size();
         ++pair)
      for (const model::Outcome& o : m.outcomes(pair))
        labels[{a.sigma_of(s), a.sigma_of(o.state)}].insert(a.action_name(a.alpha_of_pair(pair)));
  }
  using Graph =
      boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                            boost::property<boost::edge_name_t, std::string>>;
  Graph g(a.num_abstract_states());
  for (const auto& [edge, names] : labels) {
    std::string label;
    for (const std::string& n : names) label += (label.empty() ? "" : "\\n") + n;
    boost::add_edge(edge.first, edge.second, label, g);
  }
  std::vector<std::string> vertex(a.num_abstract_states());
  for (std::size_t i = 0; i < vertex.size(); ++i)
    vertex[i] = abstraction::sigma_label(static_cast<abstraction::AbstractStateId>(i)) + ": " +
                a.state_name(static_cast<abstraction::AbstractStateId>(i)) + " (" +
                std::to_string(a.members(static_cast<abstraction::AbstractStateId>(i)).size()) +
                ")";
  boost::write_graphviz(out, g, boost::make_label_writer(vertex.data()),
                        boost::make_label_writer(boost::get(boost::edge_name, g)));
}
#pragma GCC diagnostic pop

int run_abstract(AbstractCommandOptions options) {
  // A picture is of the transition graph: its format is dot, and no other can be drawn.
  const bool picture = !options.output.empty() && experiment::dot_format_of(options.output);
  if (picture && !options.format.empty() && options.format != "dot") {
    std::cerr << "rmdp: error: --format " << options.format << " cannot be drawn: --output "
              << options.output << " renders the abstract transition graph (--format dot)\n";
    return exit_usage;
  }
  if (options.format.empty()) options.format = picture ? "dot" : "text";
  try {
    const abstraction::AbstractionSettings settings = settings_of(options.abstraction);
    if (!options.output.empty()) check_output_file_flag("--output", options.output);
    const LoadedTask loaded = load_and_compile(options.task);
    const abstraction::Abstraction a = abstraction::abstract_task(loaded.task, settings);
    std::optional<abstraction::PartitionReport> report;
    if (options.verify) report = abstraction::verify_partition(a);
    auto write = [&](std::ostream& out) {
      if (options.format == "json")
        write_json(out, a, report ? &*report : nullptr);
      else if (options.format == "dot")
        write_dot(out, a);
      else
        write_text(out, a, report ? &*report : nullptr);
    };
    if (options.output.empty()) {
      write(std::cout);
      std::cout.flush();
    } else if (picture) {
      std::ostringstream dot;
      write(dot);
      experiment::render_dot(dot.str(), options.output);
    } else {
      write_file_atomically(options.output, write);
    }
    if (report && !report->is_partition()) {
      std::cerr << "rmdp abstract: the abstract states do not partition S: "
                << report->counterexample << "\n";
      return exit_error;
    }
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_abstract_command(CLI::App& parent) {
  auto options = std::make_shared<AbstractCommandOptions>();
  CLI::App* app = parent.add_subcommand("abstract",
                                        "Compute the abstract states and actions of a task "
                                        "(Section 3) and optionally verify the partition");
  add_task_options(*app, options->task);
  add_abstraction_options(*app, options->abstraction);
  app->add_flag("--verify", options->verify,
                "Check that the S_σ, computed from the semantics, partition S");
  app->add_option("--format", options->format,
                  "text (default), json (rmdp-abstraction) or dot (abstract transition graph; "
                  "the default for a picture)")
      ->check(CLI::IsMember({"text", "json", "dot"}));
  app->add_option("-o,--output", options->output,
                  "Write to this file (atomically) instead of standard output; a .svg, .png or "
                  ".pdf file is the transition graph rendered by graphviz's dot")
      ->check(non_empty_path());
  app->footer(
      "Exit status: 0 on success (and, with --verify, a partition), 1 on an error or a failed "
      "verification, 2 on a bad command line.");
  return {app, [options] { return run_abstract(*options); }};
}

}  // namespace rmdp::cli
