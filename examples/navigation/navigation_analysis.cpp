#include "navigation_analysis.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "navigation_numbers.hpp"
#include "navigation_series.hpp"
#include "rmdp/0_base/base/version.hpp"
#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/5_applications/experiment/statistics.hpp"

namespace navigation_claims {

namespace {

using rmdp::agents::EpisodeStatistics;
using rmdp::agents::PolicyKind;
using rmdp::experiment::Estimate;
using rmdp::experiment::StoredRun;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<PolicyKind, 3> kinds{PolicyKind::concrete, PolicyKind::abstract,
                                          PolicyKind::past};

class Analyser {
 public:
  Analyser(const NavigationStudy& study, std::size_t window) : study_(study), window_(window) {
    x_.episodes = study.settings.episodes;
    x_.early = std::min(early_episodes, x_.episodes);
    x_.very_early = std::min(very_early_episodes, x_.episodes);
    for (const auto& t : study.tasks)
      x_.v_star += t->optimal_value / static_cast<double>(study.tasks.size());
    for (std::size_t k = 1; k <= x_.episodes; ++k) episodes_.push_back(k);
  }

  Analysis run(const std::string& command) {
    header(command);
    tasks();
    figure1();
    figure3();
    figure4();
    transfer();
    decide_claims();
    behaviour();
    print_claims();
    an_.figure1 = figure1_.text.str();
    an_.figure3 = figure3_.text.str();
    an_.figure4 = figure4_.text.str();
    an_.report = rep_.str();
    an_.numbers = x_;
    return std::move(an_);
  }

 private:
  void header(const std::string& command);
  void tasks();
  void figure1();
  void figure3();
  void figure4();
  void transfer();
  void decide_claims();
  void behaviour();
  void print_claims();

  const NavigationStudy& study_;
  std::size_t window_;
  std::vector<std::size_t> episodes_;
  Numbers x_;
  Analysis an_;
  std::ostringstream rep_;
  CurveRows figure1_, figure3_, figure4_;
};

void Analyser::header(const std::string& command) {
  const StudySettings& s = study_.settings;
  nlohmann::json& js = an_.summary;
  js["format"] = "rmdp-navigation-claims";
  js["format_version"] = 2;
  js["rmdp_version"] = rmdp::version();
  js["command"] = command;
  js["study"] = study_.folder.string();
  js["variant"] = {{"column", study_.variant.column},
                   {"label", study_.variant.label},
                   {"task_parameters", assignments_json(study_.variant.task_parameters)},
                   {"swept", assignments_json(study_.variant.swept)}};
  js["settings"] = {{"runs_per_task", s.runs_per_task},
                    {"episodes", s.episodes},
                    {"max_steps", s.max_steps},
                    {"seed", std::to_string(s.seed)},
                    {"eval_every", s.eval_every},
                    {"window", window_},
                    {"early_episodes", x_.early},
                    {"epsilon", s.epsilon},
                    {"learning_rate", s.learning_rate},
                    {"discount", s.discount},
                    {"trace_decay", s.trace_decay},
                    {"temperature_step", s.temperature_step},
                    {"initial_temperature_without_reuse", s.tau0_without_reuse},
                    {"initial_temperature_with_reuse", s.tau0_with_reuse},
                    {"confidence_interval", "95%, Student's t with n - 1 degrees of freedom"}};
  const rmdp::abstraction::AbstractionSettings& abs = s.abstraction;
  std::vector<std::string> exclusions;
  for (const auto& e : abs.explore_except) exclusions.push_back(rmdp::abstraction::to_string(e));
  js["abstraction"] = {
      {"abstracted_types",
       abs.abstracted_types ? nlohmann::json(*abs.abstracted_types) : nlohmann::json(nullptr)},
      {"left_out_predicates", abs.left_out_predicates},
      {"semantics", rmdp::abstraction::to_string(abs.semantics)},
      {"explore_by", abs.explore_by},
      {"explore_all", abs.explore_all},
      {"explore_except", exclusions}};

  const std::size_t n = study_.tasks.size();
  const std::filesystem::path& domain = study_.domain_file;
  rep_ << "Reproduction of Figures 1, 3, 4 on "
       << (domain.parent_path().filename() / domain.filename()).string() << "\n";
  rep_ << "study: " << study_.folder.string() << " (" << study_.num_runs
       << " runs)\ncommand: " << command << "\n";
  if (study_.num_variants > 1 || study_.variant.label != "default")
    rep_ << "variant: " << study_.variant.column << " " << study_.variant.label << " ("
         << settings_text(study_.variant) << ") of " << study_.num_variants << "\n";
  rep_ << "settings: " << n << " tasks x " << s.runs_per_task << " runs = " << n * s.runs_per_task
       << " runs per agent, " << s.episodes << " episodes of at most " << s.max_steps
       << " steps, seed " << s.seed << ", V^pi after episode 1 and every " << s.eval_every
       << " episodes, smoothing window " << window_ << "\n";
  rep_ << "parameters: epsilon " << s.epsilon << ", mu " << s.learning_rate << ", gamma "
       << s.discount << ", lambda " << s.trace_decay << ", delta_tau " << s.temperature_step
       << ", tau0 " << s.tau0_without_reuse << " (no reuse) / " << s.tau0_with_reuse
       << " (reuse); trace cut-off " << s.trace_cutoff << ", Q_0 = " << s.initial_q << "\n";
  rep_ << "abstraction: abstracted types "
       << (abs.abstracted_types ? std::to_string(abs.abstracted_types->size()) + " listed"
                                : std::string("all"))
       << ", left-out predicates " << abs.left_out_predicates.size() << ", semantics "
       << rmdp::abstraction::to_string(abs.semantics);
  // Only when set, so that the report of a study with the default action sets stays as it was.
  if (abs.explore_all) rep_ << ", every abstract action explored";
  for (std::size_t i = 0; i < exclusions.size(); ++i)
    rep_ << (i ? " " : ", not explored: ") << exclusions[i];
  rep_ << "\n";
  rep_ << "confidence intervals: 95%, Student's t with n - 1 degrees of freedom over the runs\n\n";
}

void Analyser::tasks() {
  rep_ << "Tasks (V* by value iteration; b0 uniform over the non-goal cells)\n";
  rep_ << "  goal  |S|  |S_ab|  |A_ab|  mean alphas/sigma        V*\n";
  nlohmann::json& js = an_.summary;
  js["tasks"] = nlohmann::json::array();
  for (const auto& task : study_.tasks) {
    const rmdp::abstraction::Abstraction& a = task->abstraction;
    char line[160];
    std::snprintf(line, sizeof line, "  %4s  %3zu  %6zu  %6zu  %17.2f  %8.5f\n", task->goal.c_str(),
                  a.num_states(), a.num_abstract_states(), a.num_abstract_actions(),
                  a.mean_abstract_actions(), task->optimal_value);
    rep_ << line;
    js["tasks"].push_back({{"goal", task->goal},
                           {"states", a.num_states()},
                           {"abstract_states", a.num_abstract_states()},
                           {"abstract_actions", a.num_abstract_actions()},
                           {"mean_abstract_actions", a.mean_abstract_actions()},
                           {"optimal_value", task->optimal_value}});
  }
  rep_ << "  average V* = " << fixed(x_.v_star, 5) << "\n\n";
  js["optimal_value_average"] = x_.v_star;
}

// Figure 1: V^pi of the greedy policies.
void Analyser::figure1() {
  struct ValueCurve {
    std::string agent;
    Evaluated data;
    std::vector<Estimate> c;
  };
  const Runs passive_runs = study_.runs_of(passive);
  std::vector<ValueCurve> values;
  values.push_back({"concrete", evaluated(passive_runs, &EpisodeStatistics::concrete_value), {}});
  values.push_back(
      {"abs_active", evaluated(study_.runs_of(active), &EpisodeStatistics::abstract_value), {}});
  values.push_back(
      {"abs_passive", evaluated(passive_runs, &EpisodeStatistics::abstract_value), {}});
  for (ValueCurve& v : values) {
    v.c = rmdp::experiment::curve(v.data.values, 1);
    figure1_.add(v.agent, "policy_value", 1, v.data.episodes, v.c);
  }
  {
    // V* is exact per task; its row is the average over tasks (ci95 0: nothing is estimated).
    std::vector<Estimate> flat(values.front().data.episodes.size());
    for (Estimate& e : flat) e = {study_.tasks.size(), x_.v_star, 0.0, 0.0};
    figure1_.add("optimal", "policy_value", 1, values.front().data.episodes, flat);
  }
  // Per-run means over the evaluated episodes within the first `upto` episodes.
  auto value_mean = [&](const ValueCurve& v, std::size_t upto) {
    std::size_t points = 0;
    while (points < v.data.episodes.size() && v.data.episodes[points] <= upto) ++points;
    return mean_over(v.data.values, 0, points);
  };
  rep_ << "Figure 1: V^pi of the greedy policy (mean ± 95% CI over runs)\n";
  rep_ << "  agent          after ep. 1        mean ep. 1-" << x_.early
       << "     mean all          final        final/V*  settles(90%)\n";
  nlohmann::json& js = an_.summary["figure1"];
  js = nlohmann::json::object();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const ValueCurve& v = values[i];
    x_.v_early[i] = value_mean(v, x_.early);
    x_.v_all[i] = value_mean(v, x_.episodes);
    x_.v_final[i] = mean_over(v.data.values, v.data.episodes.size() - 1, v.data.episodes.size());
    x_.settles[i] = settling_episode(v.data.episodes, v.c, 0.9);
    char line[240];
    std::snprintf(line, sizeof line, "  %-12s %-17s %-17s %-17s %-17s %6.3f  %s\n", v.agent.c_str(),
                  pm(v.c.front(), 4).c_str(), pm(x_.v_early[i], 4).c_str(),
                  pm(x_.v_all[i], 4).c_str(), pm(x_.v_final[i], 4).c_str(),
                  x_.v_final[i].mean / x_.v_star,
                  x_.settles[i] ? std::to_string(*x_.settles[i]).c_str() : "never");
    rep_ << line;
    js[v.agent] = {
        {"first", estimate_json(v.c.front())},
        {"mean_first_episodes", estimate_json(x_.v_early[i])},
        {"mean_all_episodes", estimate_json(x_.v_all[i])},
        {"final", estimate_json(x_.v_final[i])},
        {"final_over_optimal", x_.v_final[i].mean / x_.v_star},
        {"settling_episode_90", x_.settles[i] ? nlohmann::json(*x_.settles[i]) : nlohmann::json()}};
  }
  rep_ << "  (settles: first evaluated episode from which the mean curve stays >= 90% of its final "
          "value)\n";
  rep_ << "  Concrete = the concrete level of the Abs-passive runs; identical to the Sarsa(lambda) "
          "runs: "
       << (study_.sarsa_equals_passive_concrete
               ? "yes (every episode's steps and return, bit for bit)"
               : "NO")
       << "\n\n";
  an_.summary["sarsa_equals_passive_concrete"] = study_.sarsa_equals_passive_concrete;
}

// Figure 3: discounted return per episode and its running sum.
void Analyser::figure3() {
  const std::size_t K = x_.episodes;
  rep_
      << "Figure 3: discounted return per episode (mean ± 95% CI over runs of the per-run means)\n";
  rep_ << "  agent              ep. 1-" << x_.very_early << "           ep. 1-" << x_.early
       << "          ep. 1-" << K << "         last 100         cumulative at " << K << "\n";
  nlohmann::json& js = an_.summary["figure3"];
  js = nlohmann::json::object();
  const std::array<Agent, 3> agents{sarsa, s2l, reuse};
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const char* id = agent_id[agents[i]];
    const Series per_run = per_episode(
        study_.runs_of(agents[i]), [](const EpisodeStatistics& e) { return e.discounted_return; });
    const Series cum = cumulative(per_run);
    figure3_.add(id, "discounted_return", 1, episodes_, rmdp::experiment::curve(per_run, 1));
    if (window_ > 1)
      figure3_.add(id, "discounted_return", window_, episodes_,
                   rmdp::experiment::curve(per_run, window_));
    figure3_.add(id, "cumulative_discounted_return", 1, episodes_, rmdp::experiment::curve(cum, 1));
    x_.g_very_early[i] = mean_over(per_run, 0, x_.very_early);
    x_.g_early[i] = mean_over(per_run, 0, x_.early);
    x_.g_all[i] = mean_over(per_run, 0, K);
    const Estimate last = mean_over(per_run, K > 100 ? K - 100 : 0, K);
    x_.g_cum[i] = mean_over(cum, K - 1, K);
    char line[240];
    std::snprintf(line, sizeof line, "  %-18s %-17s %-17s %-17s %-17s %s\n", id,
                  pm(x_.g_very_early[i], 4).c_str(), pm(x_.g_early[i], 4).c_str(),
                  pm(x_.g_all[i], 4).c_str(), pm(last, 4).c_str(), pm(x_.g_cum[i], 2).c_str());
    rep_ << line;
    js[id] = {{"mean_very_first_episodes", estimate_json(x_.g_very_early[i])},
              {"mean_first_episodes", estimate_json(x_.g_early[i])},
              {"mean_all_episodes", estimate_json(x_.g_all[i])},
              {"mean_last_100", estimate_json(last)},
              {"cumulative_final", estimate_json(x_.g_cum[i])}};
  }
  rep_ << "\n";
}

// Figure 4: policy usage of S2L-RL (with and without reuse).
void Analyser::figure4() {
  const std::size_t K = x_.episodes;
  rep_ << "Figure 4: policy usage (share of all episodes of all runs)\n";
  rep_ << "  agent        policy     all episodes   ep. 1-" << usage_split << "   ep. "
       << usage_split + 1 << "-" << K << "\n";
  nlohmann::json& js = an_.summary["figure4"];
  js = nlohmann::json::object();
  const std::array<Agent, 2> agents{reuse, s2l};
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const char* id = agent_id[agents[i]];
    std::array<Series, 3> per_run;
    for (std::size_t k = 0; k < kinds.size(); ++k)
      per_run[k] = per_episode(study_.runs_of(agents[i]), [&](const EpisodeStatistics& e) {
        return e.policy == kinds[k] ? 1.0 : 0.0;
      });
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      const char* kind = rmdp::agents::to_string(kinds[k]);
      figure4_.add(id, kind, 1, episodes_, rmdp::experiment::curve(per_run[k], 1));
      if (window_ > 1)
        figure4_.add(id, kind, window_, episodes_, rmdp::experiment::curve(per_run[k], window_));
    }
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      double& all = x_.share_all[i][k];
      double& first = x_.share_early[i][k];
      double& later = x_.share_late[i][k];
      all = mean_over(per_run[k], 0, K).mean;
      first = mean_over(per_run[k], 0, std::min(usage_split, K)).mean;
      later = K > usage_split ? mean_over(per_run[k], usage_split, K).mean : nan;
      char line[200];
      std::snprintf(line, sizeof line, "  %-12s %-9s  %11.1f%%  %10.1f%%  %10s%%\n", id,
                    rmdp::agents::to_string(kinds[k]), 100.0 * all, 100.0 * first,
                    fixed(100.0 * later, 1).c_str());
      rep_ << line;
      js[id][rmdp::agents::to_string(kinds[k])] = {
          {"all", all},
          {"first_episodes", first},
          {"later_episodes", std::isnan(later) ? nlohmann::json() : nlohmann::json(later)}};
    }
  }
  rep_
      << "  (paper, S2L-RL with reuse over 1000 episodes: concrete 86%, abstract 4%, past 10%)\n\n";
}

void Analyser::transfer() {
  rep_ << "Leave-one-out transfer: how the past policies matched each target task, and V^pi of "
          "each followed\n"
          "greedily on the target (mean over runs); own = the target's own S2L-RL abstract policy "
          "at the end\n";
  rep_ << "  target  source  target sigmas  file entries matched  sigmas with advice  V^pi(past)  "
          "V^pi(own)      V*\n";
  nlohmann::json& js = an_.summary["transfer"];
  js = nlohmann::json::array();
  for (const BindSummary& b : study_.binds) {
    const Task& target = *study_.tasks[b.target];
    const double own = study_.own_abstract_value[b.target];
    char line[200];
    std::snprintf(line, sizeof line, "  %6s  %6s  %13zu  %20.1f  %18.1f  %10.4f  %9.4f  %6.4f\n",
                  target.goal.c_str(), b.source.c_str(), b.target_states, b.matched_states,
                  b.known_states, b.value, own, target.optimal_value);
    rep_ << line;
    js.push_back({{"target", target.goal},
                  {"source", b.source},
                  {"target_abstract_states", b.target_states},
                  {"matched_states", b.matched_states},
                  {"known_states", b.known_states},
                  {"dropped_actions", b.dropped_actions},
                  {"past_policy_value", b.value},
                  {"own_abstract_policy_value", own},
                  {"optimal_value", target.optimal_value}});
  }
  rep_ << "\n";
}

void Analyser::decide_claims() {
  an_.claims = navigation_claims::decide_claims(x_);
}

// Steps, goals, fallbacks and the final W_j per agent; which policy the runs end on.
void Analyser::behaviour() {
  rep_ << "Behaviour (mean over all episodes of all runs)\n";
  rep_
      << "  agent        steps/episode  goal reached  grounding fallbacks/step  final W_j (S2L-RL: "
         "concrete, abstract, past...)\n";
  std::array<std::array<double, 3>, num_agents> dominant{};  // runs ending mostly on a kind
  nlohmann::json& js = an_.summary["behaviour"];
  js = nlohmann::json::object();
  for (std::size_t a = 0; a < num_agents; ++a) {
    double steps = 0.0, goals = 0.0, fallbacks = 0.0, episodes_n = 0.0;
    std::vector<double> w, w_runs;
    std::size_t runs_n = 0;
    for (const AgentRun& agent_run : study_.runs[a]) {
      const std::vector<EpisodeStatistics>& episodes = agent_run.stored->episodes;
      std::array<std::size_t, 3> late{};
      for (std::size_t k = episodes.size() > 100 ? episodes.size() - 100 : 0; k < episodes.size();
           ++k)
        ++late[static_cast<std::size_t>(episodes[k].policy)];
      const std::size_t late_n = std::min<std::size_t>(100, episodes.size());
      for (std::size_t k = 0; k < 3; ++k) dominant[a][k] += 2 * late[k] > late_n ? 1.0 : 0.0;
      for (const EpisodeStatistics& e : episodes) {
        steps += static_cast<double>(e.steps);
        goals += e.goal_reached ? 1.0 : 0.0;
        fallbacks += static_cast<double>(e.grounding_fallbacks);
        episodes_n += 1.0;
      }
      // W_j is 0 until j is first followed; average it over the runs that followed j.
      if (w.size() < agent_run.policy_values.size())
        w.resize(agent_run.policy_values.size(), 0.0), w_runs.resize(w.size(), 0.0);
      for (std::size_t j = 0; j < agent_run.policy_values.size(); ++j)
        if (agent_run.policy_counts.at(j) > 0) w[j] += agent_run.policy_values[j], w_runs[j] += 1.0;
      ++runs_n;
    }
    for (std::size_t k = 0; k < 3; ++k) dominant[a][k] /= static_cast<double>(runs_n);
    std::string ws;
    for (std::size_t j = 0; j < w.size(); ++j) {
      w[j] = w_runs[j] > 0.0 ? w[j] / w_runs[j] : nan;
      ws += (ws.empty() ? "" : ", ") + fixed(w[j], 4);
    }
    char line[240];
    std::snprintf(line, sizeof line, "  %-12s %13.1f  %11.1f%%  %24.3f  %s\n", agent_id[a],
                  steps / episodes_n, 100.0 * goals / episodes_n, fallbacks / std::max(1.0, steps),
                  ws.empty() ? "-" : ws.c_str());
    rep_ << line;
    js[agent_id[a]] = {{"steps_per_episode", steps / episodes_n},
                       {"goal_reached", goals / episodes_n},
                       {"grounding_fallbacks_per_step", fallbacks / std::max(1.0, steps)},
                       {"final_policy_values", w}};
  }
  rep_ << "  (W_j: the mean discounted return of the episodes that followed policy j, Algorithm 4, "
          "averaged over\n"
          "  the runs that followed j at least once)\n";
  for (Agent a : {s2l, reuse}) {
    rep_ << "  " << agent_id[a] << ": runs whose last 100 episodes mostly (> 50%) follow concrete "
         << fixed(100.0 * dominant[a][0], 1) << "%, abstract " << fixed(100.0 * dominant[a][1], 1)
         << "%, past " << fixed(100.0 * dominant[a][2], 1) << "%\n";
    js[agent_id[a]]["runs_dominated_at_end"] = {
        {"concrete", dominant[a][0]}, {"abstract", dominant[a][1]}, {"past", dominant[a][2]}};
  }
  rep_ << "\n";
}

void Analyser::print_claims() {
  rep_ << "The paper's claims on our runs (a difference counts only when the 95% CIs do not "
          "overlap)\n";
  nlohmann::json& js = an_.summary["claims"];
  js = nlohmann::json::array();
  for (const Claim& c : an_.claims) {
    rep_ << "  [" << (c.holds ? "holds" : "FAILS") << "] " << c.id << ": " << c.paper
         << "\n          " << c.evidence << "\n";
    js.push_back({{"id", c.id},
                  {"paper", c.paper},
                  {"holds", c.holds},
                  {"evidence", c.evidence},
                  {"figures", c.figures}});
  }
  rep_ << "\n";
  std::vector<std::pair<std::string, std::size_t>> sizes;
  for (const auto& task : study_.tasks)
    sizes.emplace_back(task->goal, task->abstraction.num_abstract_states());
  an_.criteria = navigation_claims::decide_criteria(x_, an_.claims, sizes);
  rep_ << "Search criteria: a variant on which the paper's results hold together\n";
  nlohmann::json& criteria = an_.summary["criteria"];
  criteria = nlohmann::json::array();
  for (const Claim& c : an_.criteria) {
    rep_ << "  [" << (c.holds ? "met" : "NOT MET") << "] " << c.id << ": " << c.paper
         << "\n          " << c.evidence << "\n";
    criteria.push_back({{"id", c.id},
                        {"criterion", c.paper},
                        {"holds", c.holds},
                        {"evidence", c.evidence},
                        {"figures", c.figures}});
  }
  rep_ << "\n";
  rep_ << "Learning time (sum over runs): ";
  an_.summary["seconds"] = {{"load", study_.load_seconds}};
  for (std::size_t a = 0; a < num_agents; ++a) {
    rep_ << (a ? ", " : "") << agent_id[a] << " " << fixed(study_.seconds[a], 2) << " s";
    an_.summary["seconds"][agent_id[a]] = study_.seconds[a];
  }
  rep_ << "; reading the study, compiling and binding " << fixed(study_.load_seconds, 2) << " s\n";
}

}  // namespace

Analysis analyse(const NavigationStudy& study, std::size_t window, const std::string& command) {
  return Analyser(study, window).run(command);
}

}  // namespace navigation_claims
