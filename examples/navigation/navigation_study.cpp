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
  s.runs_per_task =
      static_cast<std::size_t>(std::count_if(study.runs[sarsa].begin(), study.runs[sarsa].end(),
                                             [](const AgentRun& r) { return r.task == 0; }));
  return s;
}

AgentRun agent_run(const StoredRun& stored, std::size_t task) {
  AgentRun run;
  run.stored = &stored;
  run.task = task;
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

// A source task by its goal, and by its other task parameters too when they are not the target
// variant's (sources from every task of the domain file, or from another experiment).
std::string source_label(const NavigationStudy& study, const rmdp::experiment::StoredStudy& stored,
                         const rmdp::experiment::SourceRun& source) {
  if (!source.results.empty() || source.task >= stored.tasks.size())
    return "task " + std::to_string(source.task + 1) +
           (source.results.empty() ? "" : " of " + source.results.string());
  const rmdp::experiment::StudyTask& task = stored.tasks[source.task];
  std::string label = goal_of(task);
  const auto& variant_tasks = study.variant.tasks;
  if (std::find(variant_tasks.begin(), variant_tasks.end(), source.task) != variant_tasks.end())
    return label;
  std::string others;
  for (const auto& [name, value] : task.parameters)
    if (name != "goal") others += (others.empty() ? "" : ",") + name + "=" + value;
  return label + " " + (others.empty() ? "defaults" : others);
}

// The binds of every reuse run's past policies, and the targets' own abstract policy values.
void bind_past_policies(NavigationStudy& study, const rmdp::experiment::StoredStudy& stored) {
  const std::size_t n = study.tasks.size(), runs = study.settings.runs_per_task;
  std::map<std::pair<std::size_t, std::size_t>, BindSummary> binds;
  study.own_abstract_value.assign(n, 0.0);
  for (const AgentRun& run : study.runs[reuse]) {
    const StoredRun& target_run = *run.stored;
    const Task& target = *study.tasks.at(run.task);
    for (const rmdp::experiment::SourceRun& source : target_run.sources) {
      const rmdp::transfer::BoundPastPolicy b = rmdp::transfer::load_past_policy(
          policy_file(study, source), target.abstraction, target.compiled.domain_name);
      BindSummary& s = binds[{run.task, source.task}];
      s.source = source_label(study, stored, source);
      s.target = run.task;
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
    const Task& task = *study.tasks.at(run.task);
    const rmdp::learn::QFunction q =
        abstract_q_of(run.stored->folder / "abstract_policy.json", task.abstraction);
    study.own_abstract_value[run.task] +=
        rmdp::agents::policy_value(
            task.compiled.model,
            rmdp::agents::grounded_abstract_distribution(task.abstraction, q)) /
        static_cast<double>(runs);
  }
}

/// The study's domain file as found from its first run's provenance.json: study.json records it
/// relative to the experiment file's folder (so that it is the same wherever `rmdp run` started),
/// and provenance.json says where the experiment file was. Throws when that is not knowable.
fs::path default_domain_file(const rmdp::experiment::StoredStudy& stored) {
  const std::string& written = stored.tasks.front().domain_file_as_written;
  const std::string hint = "the study records its domain file as \"" + written +
                           "\", relative to the experiment file's folder, ";
  if (fs::path(written).is_absolute()) return written;
  if (stored.runs.empty())
    throw rmdp::Error(hint + "and has no run to tell where that was: name the file with --domain");
  const fs::path provenance = stored.runs.front().folder / "provenance.json";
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

// The study's domain file: `domain_file` when given, else the one the study names.
fs::path domain_file_of(const fs::path& folder, const rmdp::experiment::StoredStudy& stored,
                        fs::path domain_file) {
  for (const rmdp::experiment::StudyTask& t : stored.tasks)
    if (t.domain_file_as_written != stored.tasks.front().domain_file_as_written)
      throw rmdp::Error(folder.string() + ": the tasks come from more than one domain file");
  if (domain_file.empty()) domain_file = default_domain_file(stored);
  if (!fs::exists(domain_file))
    throw rmdp::Error("the study's domain file \"" + domain_file.string() +
                      "\" is not there: name the file with --domain");
  return domain_file;
}

// The domain file is untrusted code: each task the variants need is loaded and compiled in a
// confined child, as rmdp run compiled it, once for all variants.
void compile_tasks(const fs::path& folder, const fs::path& domain_file,
                   const std::vector<Variant>& variants, LoadedStudy& loaded) {
  loaded.compiled.resize(loaded.stored.tasks.size());
  for (const Variant& v : variants)
    for (std::size_t t : v.tasks) {
      if (loaded.compiled[t]) continue;
      const rmdp::experiment::StudyTask& task = loaded.stored.tasks.at(t);
      if (goal_of(task).empty())
        throw rmdp::Error(folder.string() + ": task " + std::to_string(task.index + 1) +
                          " has no goal parameter");
      const rmdp::domain::TaskAssignment assignment(task.parameters.begin(), task.parameters.end());
      loaded.compiled[t] = std::make_unique<rmdp::domain::CompiledTask>(
          rmdp::domain::compile_file_confined(domain_file.string(), assignment).task);
    }
}

// The variant's tasks under its abstraction settings, checked against the runs.
void build_tasks(NavigationStudy& study, const LoadedStudy& loaded) {
  for (std::size_t t : study.variant.tasks)
    study.tasks.push_back(std::make_unique<Task>(
        goal_of(loaded.stored.tasks.at(t)), *loaded.compiled.at(t), study.settings.abstraction));
  for (const AgentRun& run : study.runs[passive]) {
    Task& task = *study.tasks.at(run.task);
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

Task::Task(std::string g, const rmdp::domain::CompiledTask& c,
           const rmdp::abstraction::AbstractionSettings& settings)
    : goal(std::move(g)),
      compiled(c),
      abstraction(rmdp::abstraction::abstract_task(compiled, settings)) {}

std::vector<const StoredRun*> NavigationStudy::runs_of(Agent a) const {
  std::vector<const StoredRun*> out;
  for (const AgentRun& r : runs[a]) out.push_back(r.stored);
  return out;
}

namespace {

// The variants `only` names (a label or a column), or all of them.
std::vector<Variant> selected(std::vector<Variant> variants, const std::string& only,
                              const fs::path& folder) {
  if (only.empty()) return variants;
  std::string known;
  for (Variant& v : variants) {
    if (v.label == only || v.column == only) return {std::move(v)};
    known += (known.empty() ? "" : ", ") + v.column + " " + v.label;
  }
  throw rmdp::Error(folder.string() + ": the study has no variant \"" + only +
                    "\" (its variants: " + known + ")");
}

void load_variant(NavigationStudy& study, const LoadedStudy& loaded) {
  const Variant& v = study.variant;
  for (std::size_t a = 0; a < num_agents; ++a) {
    for (const StoredRun* run : v.runs[a]) {
      const auto local = std::find(v.tasks.begin(), v.tasks.end(), run->task) - v.tasks.begin();
      study.runs[a].push_back(agent_run(*run, static_cast<std::size_t>(local)));
    }
    for (const AgentRun& run : study.runs[a]) study.seconds[a] += run.wall_seconds;
    study.num_runs += study.runs[a].size();
  }
  study.settings = settings_of(study);
  build_tasks(study, loaded);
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
  bind_past_policies(study, loaded.stored);
}

}  // namespace

LoadedStudy load_navigation_study(const fs::path& folder, const fs::path& domain_file,
                                  const std::string& only_variant) {
  const auto start = std::chrono::steady_clock::now();
  LoadedStudy loaded;
  loaded.stored = rmdp::experiment::load_stored_study(folder);
  const rmdp::experiment::StoredStudy& stored = loaded.stored;
  if (!stored.missing.empty())
    throw rmdp::Error(folder.string() + ": " + std::to_string(stored.missing.size()) +
                      " runs of the study are missing (the claims need all of them; `rmdp run` "
                      "the experiment file again to finish it)");
  for (std::size_t a = 0; a < num_agents; ++a) {
    if (std::none_of(stored.parts.begin(), stored.parts.end(),
                     [&](const auto& p) { return p.name == agent_id[a]; }))
      throw rmdp::Error(
          folder.string() + ": the study has no part named \"" + agent_id[a] +
          "\" (the claims check needs the parts of examples/navigation/navigation.toml)");
    if (std::none_of(stored.runs.begin(), stored.runs.end(),
                     [&](const StoredRun& r) { return r.part == agent_id[a]; }))
      throw rmdp::Error(folder.string() + ": the part \"" + agent_id[a] + "\" has no runs");
  }
  const fs::path domain = domain_file_of(folder, stored, domain_file);
  const std::vector<Variant> all = group_variants(stored, folder, parameter_defaults(domain));
  const std::vector<Variant> variants = selected(all, only_variant, folder);
  compile_tasks(folder, domain, variants, loaded);
  for (const Variant& v : variants) {
    NavigationStudy& study = loaded.variants.emplace_back();
    study.folder = folder;
    study.domain_file = domain;
    study.variant = v;
    study.num_variants = all.size();
    load_variant(study, loaded);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (NavigationStudy& study : loaded.variants) study.load_seconds = seconds;
  return loaded;
}

}  // namespace navigation_claims
