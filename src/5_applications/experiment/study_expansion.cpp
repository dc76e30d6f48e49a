#include "study_expansion.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

#include "part_keys.hpp"
#include "sha256.hpp"
#include "toml_reading.hpp"
#include "transfer_sources.hpp"

namespace rmdp::experiment::detail {
namespace {

std::vector<std::string> part_names(const ExperimentDescription& d) {
  std::vector<std::string> names;
  for (const PartDescription& part : d.parts) names.push_back(part.name);
  return names;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& names) {
  const std::string close = close_name(name, names);
  return close.empty() ? std::string() : "; did you mean " + close + "?";
}

/// A transfer source part must learn an abstract policy.
void check_source_part(const Place& at, const std::string& where, Algorithm algorithm) {
  if (algorithm == Algorithm::sarsa)
    fail(at, "the source part" + where + " is sarsa, which learns no abstract policy");
}

/// The parts in the order their runs are generated: by stage, then as declared; with stages.
class PartOrder {
 public:
  PartOrder(const ExperimentDescription& d, const ReadOtherStudy& read_other)
      : d_(d), read_other_(read_other), stage_(d.parts.size()) {
    for (std::size_t p = 0; p < d.parts.size(); ++p) visit(p, {});
  }
  std::size_t stage(std::size_t part) const { return *stage_[part]; }
  std::optional<std::size_t> internal_source(std::size_t part) const {
    const auto found = source_.find(part);
    return found == source_.end() ? std::nullopt : std::optional(found->second);
  }
  const Study* external(std::size_t part) const {
    const auto found = external_.find(part);
    return found == external_.end() ? nullptr : found->second;
  }

 private:
  void visit(std::size_t p, std::vector<std::size_t> path) {
    if (stage_[p]) return;
    const PartDescription& part = d_.parts[p];
    path.push_back(p);
    if (!part.transfer) {
      stage_[p] = 0;
      return;
    }
    const TransferDescription& t = *part.transfer;
    if (!t.experiment.empty()) {
      stage_[p] = 1 + external_stage(p, t);
      return;
    }
    const std::vector<std::string> names = part_names(d_);
    const auto found = std::find(names.begin(), names.end(), t.from);
    if (found == names.end())
      fail(t.from_place,
           "no algorithm entry is named \"" + t.from + "\"" + did_you_mean(t.from, names));
    const auto s = static_cast<std::size_t>(found - names.begin());
    const auto on_path = std::find(path.begin(), path.end(), s);
    if (on_path != path.end()) {
      std::string cycle;
      for (auto it = on_path; it != path.end(); ++it) cycle += d_.parts[*it].name + " -> ";
      fail(t.from_place, "transfer sources form a cycle: " + cycle + d_.parts[s].name);
    }
    check_source_part(t.from_place, " " + t.from, d_.parts[s].algorithm);
    visit(s, path);
    source_[p] = s;
    stage_[p] = 1 + *stage_[s];
  }

  std::size_t external_stage(std::size_t p, const TransferDescription& t) {
    const Study& other = read_other_(t);
    external_[p] = &other;
    const std::string where = " " + t.from + " of " + t.experiment_as_given;
    std::vector<std::string> names;
    for (const StudyPart& part : other.parts) names.push_back(part.name);
    const auto found = std::find(names.begin(), names.end(), t.from);
    if (found == names.end())
      fail(t.from_place, t.experiment_as_given + " has no algorithm entry named \"" + t.from +
                             "\"" + did_you_mean(t.from, names));
    const StudyPart& source = other.parts[static_cast<std::size_t>(found - names.begin())];
    check_source_part(t.from_place, where, source.algorithm);
    std::size_t stage = 0;
    bool saved = true;
    std::size_t runs = 0;
    for (const RunSpec& run : other.runs)
      if (run.part == t.from) {
        stage = run.stage;
        saved = saved && run.save_abstract_policy;
        runs = std::max(runs, run.run + 1);
      }
    if (!saved)
      fail(t.from_place,
           "the source part" + where +
               " does not save its abstract policy: add save = [\"abstract_policy\"] to it");
    if (runs < d_.runs)
      fail(t.from_place, t.experiment_as_given + " has " + std::to_string(runs) + " runs of " +
                             t.from + ", fewer than this experiment's " + std::to_string(d_.runs));
    return stage;
  }

  const ExperimentDescription& d_;
  const ReadOtherStudy& read_other_;
  std::vector<std::optional<std::size_t>> stage_;
  std::map<std::size_t, std::size_t> source_;
  std::map<std::size_t, const Study*> external_;
};

TransferSource transfer_source(const TransferDescription& t) {
  return TransferSource{t.from,
                        t.experiment,
                        t.results,
                        t.include_own_task,
                        t.experiment_as_given,
                        t.results_as_given,
                        t.vary};
}

/// The grid point of a transfer's source part that a target grid point takes: its position in
/// this study's part, or the swept values of another study's runs.
struct SourcePoint {
  std::size_t internal = 0;
  Assignments external;
};

class RunBuilder {
 public:
  RunBuilder(const ExperimentDescription& d, Study& study, const PartOrder& order)
      : d_(d), study_(study), order_(order) {}

  void add_part(std::size_t p) {
    const PartDescription& part = d_.parts[p];
    const Study* other = order_.external(p);
    std::optional<SourceTasks> source_tasks;
    if (part.transfer)
      source_tasks.emplace(*part.transfer, study_.tasks,
                           other != nullptr ? other->tasks : study_.tasks, other != nullptr);
    const std::vector<GridPoint> points = grid_points(part);
    for (std::size_t g = 0; g < points.size(); ++g) {
      const SourcePoint from = part.transfer ? source_point(p, points[g]) : SourcePoint{};
      for (const StudyTask& task : study_.tasks) {
        const std::vector<SourceRun> sources =
            source_tasks ? source_tasks->of(task) : std::vector<SourceRun>{};
        for (std::size_t r = 0; r < d_.runs; ++r) add_run(p, g, points[g], task, r, sources, from);
      }
    }
  }

 private:
  void add_run(std::size_t p, std::size_t g, const GridPoint& point, const StudyTask& task,
               std::size_t r, std::vector<SourceRun> sources, const SourcePoint& from) {
    const PartDescription& part = d_.parts[p];
    RunSpec run;
    run.part = part.name;
    run.task = task.index;
    run.run = r;
    run.settings.algorithm = part.algorithm;
    std::uint64_t seed_stream = 0;
    for (const auto& [key, value] : point) {
      if (key == "seed_stream")
        seed_stream = value->get<std::uint64_t>();
      else
        apply_parameter(key, *value, run);
      if (part.parameters.at(key).swept()) run.swept.emplace_back(key, assignment_text(*value));
    }
    run.settings.runs = 1;
    run.settings.first_run = r;
    run.settings.seed = derive_seed(d_.seed, seed_stream + task.index);
    if (part.transfer) run.transfer = transfer_source(*part.transfer);
    for (SourceRun& source : sources) source.run = r;
    run.sources = std::move(sources);
    for (SourceRun& source : run.sources) source.id = id_of(source, p, from);
    run.save_abstract_policy = part.save_abstract_policy;
    run.save_q = part.save_q;
    run.stage = order_.stage(p);
    run.id = sha256_hex(resolved_settings_json(study_, run)).substr(0, 16);
    ids_[{p, g, run.task, run.run}] = run.id;
    study_.runs.push_back(std::move(run));
  }

  SourcePoint source_point(std::size_t p, const GridPoint& point) const {
    const PartDescription& part = d_.parts[p];
    SourcePoint from;
    if (const std::optional<std::size_t> s = order_.internal_source(p)) {
      from.internal = source_grid_point(part, point, d_.parts[*s]);
      return from;
    }
    const Study& other = *order_.external(p);
    for (const StudyPart& source : other.parts)
      if (source.name == part.transfer->from)
        from.external = other_source_grid_point(part, point, source, other);
    return from;
  }

  std::string id_of(const SourceRun& source, std::size_t target, const SourcePoint& from) const {
    if (const std::optional<std::size_t> s = order_.internal_source(target))
      return ids_.at({*s, from.internal, source.task, source.run});
    const Study& other = *order_.external(target);
    const std::string& part = d_.parts[target].transfer->from;
    for (const RunSpec& run : other.runs)
      if (run.part == part && run.task == source.task && run.run == source.run &&
          run.swept == from.external)
        return run.id;
    return {};
  }

  const ExperimentDescription& d_;
  Study& study_;
  const PartOrder& order_;
  /// Run ids by part, grid point, task and run number.
  std::map<std::tuple<std::size_t, std::size_t, std::size_t, std::size_t>, std::string> ids_;
};

/// A transfer source saves its abstract policy at every grid point, which a policy file cannot
/// hold for linked action variables.
void check_source_saves(const ExperimentDescription& d, std::size_t source, std::size_t target) {
  const ParameterValues& values = d.parts[source].parameters.at("action_variables");
  for (std::size_t i = 0; i < values.values.size() && i < values.places.size(); ++i) {
    if (values.values[i] != "linked") continue;
    const std::string entry = element_key("algorithm", source);
    const std::string hint =
        values.places[i].key.starts_with(entry + ".") ? "" : " (for " + entry + ")";
    fail(values.places[i], std::string(linked_not_saved) + hint + "; " + d.parts[target].name +
                               " transfers from this part, and a source saves its policy");
  }
}

/// Fails when the study would have more than max_study_runs runs.
void check_run_count(const ExperimentDescription& d, std::size_t tasks) {
  std::size_t total = 0;
  for (const PartDescription& part : d.parts) {
    std::size_t runs = d.runs;
    const auto times = [&](std::size_t n) {
      runs = runs > max_study_runs / n ? max_study_runs + 1 : runs * n;
    };
    times(tasks);
    for (const auto& [key, values] : part.parameters) times(values.values.size());
    total = std::min(total + runs, max_study_runs + 1);
  }
  if (total > max_study_runs)
    fail(d.runs_place, "the study would have more than " + std::to_string(max_study_runs) +
                           " runs (parts x grid points x tasks x runs)");
}

}  // namespace

Study expand_study(ExperimentDescription d, const ReadOtherStudy& read_other) {
  Study study;
  study.name = d.name;
  study.file = d.file;
  study.seed = d.seed;
  for (const DomainDescription& domain : d.domains)
    for (const Assignments& parameters : domain.tasks)
      study.tasks.push_back(StudyTask{study.tasks.size(), domain.file, domain.sha256, parameters,
                                      domain.file_as_given});
  check_run_count(d, study.tasks.size());
  const PartOrder order(d, read_other);
  for (std::size_t p = 0; p < d.parts.size(); ++p)
    if (const std::optional<std::size_t> s = order.internal_source(p)) {
      check_source_saves(d, *s, p);
      d.parts[*s].save_abstract_policy = true;
    }
  for (const PartDescription& part : d.parts) {
    StudyPart summary{part.name, part.algorithm, part.swept(), std::nullopt};
    if (part.transfer) summary.transfer = transfer_source(*part.transfer);
    study.parts.push_back(std::move(summary));
  }
  std::vector<std::size_t> parts(d.parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p) parts[p] = p;
  std::stable_sort(parts.begin(), parts.end(),
                   [&](std::size_t a, std::size_t b) { return order.stage(a) < order.stage(b); });
  RunBuilder builder(d, study, order);
  for (std::size_t p : parts) builder.add_part(p);
  study.resolved_json = resolved_experiment_json(d);
  return study;
}

}  // namespace rmdp::experiment::detail
