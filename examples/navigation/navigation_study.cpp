#include "navigation_study.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"

namespace navigation_claims {

namespace {

namespace fs = std::filesystem;
using rmdp::experiment::StoredRun;
using Json = nlohmann::json;

Json read_json(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw rmdp::Error(file.string() + ": cannot be read");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw rmdp::Error(file.string() + ": not valid JSON: " + e.what());
  }
}

// The member `key` of `object` as a T; a missing or ill-typed member names the file and key.
template <typename T>
T get(const fs::path& file, const Json& object, const char* key) {
  try {
    return object.at(key).get<T>();
  } catch (const Json::exception&) {
    throw rmdp::Error(file.string() + ": \"" + key + "\" is missing or of the wrong type");
  }
}

std::uint64_t seed_of(const fs::path& file, const std::string& digits) {
  std::uint64_t seed = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), seed);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size())
    throw rmdp::Error(file.string() + ": \"seed\" is not a string of decimal digits");
  return seed;
}

rmdp::abstraction::AbstractionSettings abstraction_of(const fs::path& file, const Json& a) {
  rmdp::abstraction::AbstractionSettings s;
  if (!a.at("abstracted_types").is_null())
    s.abstracted_types = get<std::vector<std::string>>(file, a, "abstracted_types");
  s.left_out_predicates = get<std::vector<std::string>>(file, a, "left_out_predicates");
  s.explore_by = get<std::vector<std::string>>(file, a, "explore_by");
  // Absent from the run.json of studies stored before the two settings existed: the defaults.
  if (a.contains("explore_all")) s.explore_all = get<bool>(file, a, "explore_all");
  if (a.contains("explore_except"))
    for (const std::string& text : get<std::vector<std::string>>(file, a, "explore_except")) {
      const auto exclusion = rmdp::abstraction::explore_exclusion_from_string(text);
      if (!exclusion)
        throw rmdp::Error(file.string() + ": \"explore_except\" holds \"" + text +
                          "\", not PREDICATE:ACTION");
      s.explore_except.push_back(*exclusion);
    }
  const auto semantics =
      rmdp::abstraction::semantics_from_name(get<std::string>(file, a, "semantics"));
  const auto substitution =
      rmdp::abstraction::substitution_from_name(get<std::string>(file, a, "substitution"));
  const auto variables =
      rmdp::abstraction::action_variables_from_name(get<std::string>(file, a, "action_variables"));
  if (!semantics || !substitution || !variables)
    throw rmdp::Error(file.string() + ": unknown abstraction setting value");
  s.semantics = *semantics;
  s.substitution = *substitution;
  s.action_variables = *variables;
  return s;
}

// The parts' settings, from the first run of each (every run of a part has the same ones).
StudySettings settings_of(const NavigationStudy& study) {
  StudySettings s;
  const fs::path manifest = study.folder / "study.json";
  s.seed = seed_of(manifest, get<std::string>(manifest, read_json(manifest), "seed"));
  auto settings = [&](Agent a) {
    const fs::path file = study.runs[a].front().stored->folder / "run.json";
    return std::pair{file, read_json(file).at("settings")};
  };
  const auto [file, learner] = settings(s2l);
  s.episodes = get<std::size_t>(file, learner, "episodes");
  s.max_steps = get<std::size_t>(file, learner, "max_steps");
  s.epsilon = get<double>(file, learner, "epsilon");
  s.learning_rate = get<double>(file, learner, "learning_rate");
  s.discount = get<double>(file, learner, "discount");
  s.trace_decay = get<double>(file, learner, "trace_decay");
  s.trace_cutoff = get<double>(file, learner, "trace_cutoff");
  s.initial_q = get<double>(file, learner, "initial_q");
  s.temperature_step = get<double>(file, learner, "temperature_step");
  s.tau0_without_reuse = get<double>(file, learner, "initial_temperature");
  s.abstraction = abstraction_of(file, learner.at("abstraction"));
  const auto [reuse_file, reuse_learner] = settings(reuse);
  s.tau0_with_reuse = get<double>(reuse_file, reuse_learner, "initial_temperature");
  const auto [passive_file, passive_learner] = settings(passive);
  s.eval_every = get<std::size_t>(passive_file, passive_learner, "eval_every");
  s.runs_per_task = static_cast<std::size_t>(
      std::count_if(study.runs[sarsa].begin(), study.runs[sarsa].end(),
                    [](const AgentRun& r) { return r.stored->task == 0; }));
  return s;
}

AgentRun agent_run(const StoredRun& stored) {
  AgentRun run;
  run.stored = &stored;
  const fs::path record = stored.folder / "run.json";
  const Json results = read_json(record).at("results");
  run.policy_values = get<std::vector<double>>(record, results, "policy_values");
  run.policy_counts = get<std::vector<std::size_t>>(record, results, "policy_counts");
  const fs::path provenance = stored.folder / "provenance.json";
  if (fs::exists(provenance))
    run.wall_seconds = get<double>(provenance, read_json(provenance), "wall_seconds");
  return run;
}

bool same_concrete_learner(const std::vector<AgentRun>& a, const std::vector<AgentRun>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& x = a[i].stored->episodes;
    const auto& y = b[i].stored->episodes;
    if (a[i].stored->task != b[i].stored->task || a[i].stored->run != b[i].stored->run ||
        x.size() != y.size())
      return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k].steps != y[k].steps || x[k].discounted_return != y[k].discounted_return)
        return false;
  }
  return true;
}

// Q_ab as the abstract policy file of a run records it, on the same task's abstraction.
rmdp::learn::QFunction abstract_q_of(const fs::path& file,
                                     const rmdp::abstraction::Abstraction& abstraction) {
  const rmdp::transfer::AbstractPolicyRecord record = rmdp::transfer::load_policy_file(file);
  rmdp::learn::QFunction q(abstraction.num_abstract_states(), abstraction.num_abstract_actions());
  for (const rmdp::transfer::StateEntry& entry : record.states) {
    const auto sigma = abstraction.find_state(entry.state);
    if (!sigma)
      throw rmdp::Error(file.string() + ": " + entry.state + " is not a sigma of its task");
    for (const rmdp::transfer::ActionValue& action : entry.actions) {
      const auto alpha = abstraction.find_action(action.action);
      if (!alpha) throw rmdp::Error(file.string() + ": unknown abstract action " + action.action);
      q(*sigma, *alpha) = action.q;
    }
  }
  return q;
}

fs::path policy_file(const NavigationStudy& study, const rmdp::experiment::SourceRun& source) {
  const fs::path results = source.results.empty() ? study.folder : source.results;
  return results / "runs" / source.id / "abstract_policy.json";
}

// The leave-one-out binds of every reuse run, and the targets' own abstract policy values.
void bind_past_policies(NavigationStudy& study) {
  const std::size_t n = study.tasks.size(), runs = study.settings.runs_per_task;
  std::map<std::pair<std::size_t, std::size_t>, BindSummary> binds;
  study.own_abstract_value.assign(n, 0.0);
  for (const AgentRun& run : study.runs[reuse]) {
    const StoredRun& target_run = *run.stored;
    const Task& target = *study.tasks.at(target_run.task);
    for (const rmdp::experiment::SourceRun& source : target_run.sources) {
      const rmdp::transfer::BoundPastPolicy b = rmdp::transfer::load_past_policy(
          policy_file(study, source), target.abstraction, target.compiled.domain_name);
      BindSummary& s = binds[{target_run.task, source.task}];
      s.source = source.task;
      s.target = target_run.task;
      s.target_states = target.abstraction.num_abstract_states();
      s.value += rmdp::agents::policy_value(
          target.compiled.model,
          rmdp::agents::past_policy_distribution(target.abstraction, b.policy));
      s.matched_states += static_cast<double>(b.statistics.matched_states);
      s.known_states += static_cast<double>(b.statistics.known_states);
      s.dropped_actions += static_cast<double>(b.statistics.dropped_actions);
    }
  }
  for (auto& [key, s] : binds) {
    s.matched_states /= static_cast<double>(runs);
    s.known_states /= static_cast<double>(runs);
    s.dropped_actions /= static_cast<double>(runs);
    s.value /= static_cast<double>(runs);
    study.binds.push_back(s);
  }
  for (const AgentRun& run : study.runs[s2l]) {
    const Task& task = *study.tasks.at(run.stored->task);
    const rmdp::learn::QFunction q =
        abstract_q_of(run.stored->folder / "abstract_policy.json", task.abstraction);
    study.own_abstract_value[run.stored->task] +=
        rmdp::agents::policy_value(
            task.compiled.model,
            rmdp::agents::grounded_abstract_distribution(task.abstraction, q)) /
        static_cast<double>(runs);
  }
}

/// The study's domain file as found from its first run's provenance.json: study.json records it
/// relative to the experiment file's folder (so that it is the same wherever `rmdp run` started),
/// and provenance.json says where the experiment file was. Throws when that is not knowable.
fs::path default_domain_file(const NavigationStudy& study) {
  const std::string& written = study.stored.tasks.front().domain_file_as_written;
  const std::string hint = "the study records its domain file as \"" + written +
                           "\", relative to the experiment file's folder, ";
  if (fs::path(written).is_absolute()) return written;
  if (study.stored.runs.empty())
    throw rmdp::Error(hint + "and has no run to tell where that was: name the file with --domain");
  const fs::path provenance = study.stored.runs.front().folder / "provenance.json";
  std::ifstream in(provenance);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  const auto text = [&j](const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>()
                                                                  : std::string();
  };
  const fs::path experiment = text("experiment_file");
  const fs::path cwd = text("working_directory");
  if (experiment.empty() || (experiment.is_relative() && cwd.empty()))
    throw rmdp::Error(hint + "and " + provenance.string() +
                      " does not say where that was: name the file with --domain");
  const fs::path where = experiment.is_absolute() ? experiment : cwd / experiment;
  const fs::path domain = (where.parent_path() / written).lexically_normal();
  if (!fs::exists(domain))
    throw rmdp::Error(hint + "and the experiment file was \"" + where.string() +
                      "\" when the study ran, but \"" + domain.string() +
                      "\" is not there now: name the file with --domain");
  return domain;
}

void compile_tasks(NavigationStudy& study) {
  for (const rmdp::experiment::StudyTask& t : study.stored.tasks)
    if (t.domain_file_as_written != study.stored.tasks.front().domain_file_as_written)
      throw rmdp::Error(study.folder.string() + ": the tasks come from more than one domain file");
  if (study.domain_file.empty()) study.domain_file = default_domain_file(study);
  if (!fs::exists(study.domain_file))
    throw rmdp::Error("the study's domain file \"" + study.domain_file.string() +
                      "\" is not there: name the file with --domain");
  // The domain file is untrusted code: each task is loaded and compiled in a confined child, as
  // rmdp run compiled it.
  for (const rmdp::experiment::StudyTask& t : study.stored.tasks) {
    std::string goal;
    for (const auto& [name, value] : t.parameters)
      if (name == "goal") goal = value;
    if (goal.empty())
      throw rmdp::Error(study.folder.string() + ": task " + std::to_string(t.index + 1) +
                        " has no goal parameter");
    const rmdp::domain::TaskAssignment assignment(t.parameters.begin(), t.parameters.end());
    study.tasks.push_back(std::make_unique<Task>(
        goal, rmdp::domain::compile_file_confined(study.domain_file.string(), assignment).task,
        study.settings.abstraction));
  }
  for (const AgentRun& run : study.runs[passive]) {
    Task& task = *study.tasks.at(run.stored->task);
    if (run.stored->num_abstract_states != task.abstraction.num_abstract_states() ||
        run.stored->num_states != task.abstraction.num_states())
      throw rmdp::Error(study.folder.string() + ": the domain file of task " + task.goal +
                        " no longer compiles to the study's task");
    if (!run.stored->optimal_value)
      throw rmdp::Error(study.folder.string() + ": the abs_passive runs were not evaluated");
    task.optimal_value = *run.stored->optimal_value;
  }
}

}  // namespace

Task::Task(std::string g, rmdp::domain::CompiledTask c,
           const rmdp::abstraction::AbstractionSettings& settings)
    : goal(std::move(g)),
      compiled(std::move(c)),
      abstraction(rmdp::abstraction::abstract_task(compiled, settings)) {}

std::vector<const StoredRun*> NavigationStudy::runs_of(Agent a) const {
  std::vector<const StoredRun*> out;
  for (const AgentRun& r : runs[a]) out.push_back(r.stored);
  return out;
}

NavigationStudy load_navigation_study(const fs::path& folder, const fs::path& domain_file) {
  const auto start = std::chrono::steady_clock::now();
  NavigationStudy study;
  study.folder = folder;
  study.domain_file = domain_file;
  study.stored = rmdp::experiment::load_stored_study(folder);
  if (!study.stored.missing.empty())
    throw rmdp::Error(folder.string() + ": " + std::to_string(study.stored.missing.size()) +
                      " runs of the study are missing (the claims need all of them; `rmdp run` "
                      "the experiment file again to finish it)");
  for (std::size_t a = 0; a < num_agents; ++a) {
    if (std::none_of(study.stored.parts.begin(), study.stored.parts.end(),
                     [&](const auto& p) { return p.name == agent_id[a]; }))
      throw rmdp::Error(
          folder.string() + ": the study has no part named \"" + agent_id[a] +
          "\" (the claims check needs the parts of examples/navigation/navigation.toml)");
    for (const StoredRun& run : study.stored.runs)
      if (run.part == agent_id[a]) study.runs[a].push_back(agent_run(run));
    if (study.runs[a].empty())
      throw rmdp::Error(folder.string() + ": the part \"" + agent_id[a] + "\" has no runs");
    for (const AgentRun& run : study.runs[a]) study.seconds[a] += run.wall_seconds;
  }
  study.settings = settings_of(study);
  compile_tasks(study);
  // Figure 1's Concrete curve is the evaluated concrete level of the Abs-passive runs; it stands
  // for Sarsa(lambda) only while S2lRl following pi_c reproduces SarsaLambda::run_episode bit for
  // bit (s2l_rl.hpp promises it). If that ever breaks, say so instead of plotting the wrong curve.
  study.sarsa_equals_passive_concrete =
      same_concrete_learner(study.runs[sarsa], study.runs[passive]);
  if (!study.sarsa_equals_passive_concrete)
    throw rmdp::Error(
        "the Sarsa(lambda) runs and the concrete level of the Abs-passive runs differ although "
        "they have the same seeds (S2lRl following pi_c no longer reproduces "
        "SarsaLambda::run_episode): Figure 1's Concrete curve would not be Sarsa(lambda)'s; "
        "evaluate the Sarsa(lambda) runs instead");
  bind_past_policies(study);
  study.load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return study;
}

}  // namespace navigation_claims
