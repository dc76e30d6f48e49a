// `rmdp check FILE [--task NAME=VALUE ...] [--time-limit SECONDS]`: load, check and compile a
// domain, then print what it contains and what the compilation produced.

#include <algorithm>
#include <cstddef>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "report_error.hpp"
#include "rmdp/2_front_end/domain/reachability.hpp"
#include "rmdp/4_learning/eval/goal_probability.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

struct CheckOptions {
  TaskOptions task;
  bool strict = false;
};

std::string plural(std::size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

/// "target=c3 (default), size=4 (--task)" or "(none)".
std::string describe_parameters(const LoadedTask& loaded, const TaskOptions& options) {
  if (loaded.task.parameters.empty()) return "(none)";
  std::string out;
  for (const auto& [name, value] : loaded.task.parameters) {
    const bool given =
        std::any_of(options.task.begin(), options.task.end(),
                    [&](const std::string& flag) { return parse_task_flag(flag).first == name; });
    if (!out.empty()) out += ", ";
    out += name + "=" + value + (given ? " (--task)" : " (default)");
  }
  return out;
}

void print_summary(std::ostream& out, const LoadedTask& loaded, const TaskOptions& options,
                   const domain::ReachabilityReport& reach) {
  const domain::Domain& d = loaded.domain;
  const domain::CompiledTask& task = loaded.task;
  const model::TabularRmdp& model = task.model;
  const model::Vocabulary& vocabulary = *d.vocabulary;

  std::size_t fluents = 0, derived = 0, observed = 0, action_predicates = 0;
  for (PredicateId p = 0; p < vocabulary.num_predicates(); ++p) {
    if (vocabulary.predicate(p).kind == model::PredicateKind::action) {
      ++action_predicates;
      continue;
    }
    const bool is_derived = p < d.role.size() && d.role[p] == domain::StateRole::derived;
    ++(is_derived ? derived : fluents);
    if (p < task.observed.size() && task.observed[p]) ++observed;
  }
  std::size_t goals = 0;
  for (StateId s = 0; s < model.num_states(); ++s) goals += model.is_goal(s) ? 1 : 0;
  const domain::CompileStatistics& stats = task.statistics;

  auto row = [&out](const std::string& key, const std::string& value) {
    out << std::left << std::setw(19) << key << value << '\n';
  };
  auto count = [](std::size_t n) { return std::to_string(n); };
  auto number = [](double x) {
    std::ostringstream os;
    os << std::setprecision(6) << (x == 0.0 ? 0.0 : x);  // never "-0"
    return os.str();
  };
  auto seconds = [](double s) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << s << " s";
    return os.str();
  };

  row("domain", task.domain_name + " (" + options.file + ")");
  row("task parameters", describe_parameters(loaded, options));
  row("types", count(vocabulary.num_types()));
  row("constants", count(vocabulary.num_constants()));
  row("state predicates", count(fluents + derived) + " (" + count(fluents) + " fluent, " +
                              count(derived) + " derived; " + count(observed) + " observed)");
  row("static predicates", count(d.statics.size()) + " (" + plural(d.facts.size(), "fact") + ")");
  row("action predicates",
      count(action_predicates) + " (" + plural(d.actions.size(), "schema") + ")");
  row("reachable states", count(model.num_states()));
  row("ground actions", count(model.num_actions()));
  row("(s,a) pairs", count(model.num_pairs()));
  row("transitions", count(model.num_transitions()));
  row("goal states", count(goals));
  // Only for domains that declare terminal states: the summary of others is as it was.
  if (!d.terminals.empty()) row("terminal states", count(reach.terminal_states));
  std::string reach_row =
      count(reach.reach_goal) + " of " + count(reach.states) + " states can reach a goal";
  if (!reach.dead_ends.empty())
    reach_row += "; dead ends: " + plural(reach.dead_ends.size(), "state") + ", e.g. " +
                 model.state_name(reach.dead_ends.front());
  row("goal reachable", reach_row);
  // What planners report: the optimal value and the optimal probability of ever reaching a goal
  // (MAXPROB, undiscounted), both from b0.
  const eval::ValueIterationResult vi = eval::value_iteration(model, 1e-9);
  double v0 = 0.0;
  const auto b0 = model.initial_distribution();
  for (StateId s = 0; s < b0.size(); ++s) v0 += b0[s] * vi.values[s];
  const eval::GoalProbabilityResult maxprob = eval::max_goal_probability(model, 1e-10);
  row("V*(b0)", number(v0) + " (value iteration, discount " + number(model.discount()) + ")");
  row("goal probability",
      number(maxprob.from_initial) + " from b0 (MAXPROB: the best policy's, undiscounted)");
  row("constraints", plural(d.constraints.size(), "constraint") + ", " +
                         plural(stats.constraint_checks, "check") + " (states x constraints): ok");
  row("time", seconds(loaded.load_seconds + loaded.compile_seconds) + " (load " +
                  seconds(loaded.load_seconds) + ", compile " + seconds(loaded.compile_seconds) +
                  ")");
}

// A domain whose episodes can never reach a goal compiles, and may be meant (a domain under
// construction, a task scored by its costs until the horizon), so by default this is a warning;
// --strict makes it an error for scripts that check domain files.
bool no_goal_reachable(const domain::ReachabilityReport& reach) {
  return reach.initial_states > 0 && reach.initial_reach_goal == 0;
}

int run_check(const CheckOptions& options) {
  try {
    const LoadedTask loaded = load_and_compile(options.task);
    const domain::ReachabilityReport reach = domain::analyse_reachability(loaded.task.model);
    print_summary(std::cout, loaded, options.task, reach);
    if (no_goal_reachable(reach)) {
      std::cout.flush();
      const std::string problem =
          options.task.file + ": no goal is reachable from " +
          (reach.initial_states == 1
               ? std::string("the initial state")
               : "any of the " + plural(reach.initial_states, "initial state"));
      if (options.strict) {
        std::cerr << "rmdp: error: " << problem << " (--strict)\n";
        return exit_error;
      }
      std::cerr << "rmdp: warning: " << problem << " (an error with --strict)\n";
    }
    std::cout << "ok\n";
    std::cout.flush();
    return exit_ok;
  } catch (...) {
    report_current_exception(std::cerr);
    return exit_error;
  }
}

}  // namespace

Command add_check_command(CLI::App& parent) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* app = parent.add_subcommand(
      "check", "Load, check and compile a domain for one task, and print a summary of the model");
  add_task_options(*app, options->task);
  app->add_flag("--strict", options->strict,
                "An error (exit 1), not a warning, when no goal is reachable from any initial "
                "state");
  app->footer(
      "Exit status: 0 when the domain compiles, 1 on an error in the domain or the task "
      "(printed as FILE:LINE:COL: error: ...) and with --strict when no goal is reachable from "
      "any initial state, 2 on a bad command line.");
  return Command{app, [options] { return run_check(*options); }};
}

}  // namespace rmdp::cli
