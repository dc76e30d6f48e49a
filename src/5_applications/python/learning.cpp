// rmdp.learn: R runs of Sarsa(lambda), active, passive or S2L-RL by experiment::run_experiment,
// and its results (rmdp.LearningResult, rmdp.Run) as numpy arrays: each run's episodes and Q
// tables are read-only views of the library's result, the (runs, episodes) statistics one copy.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "handles.hpp"
#include "interrupt.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/4_learning/agents/episode_statistics.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "task_or_abstraction.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

using agents::EpisodeStatistics;
using experiment::Algorithm;

/// What rmdp.learn returns: the library's result and the settings that produced it.
struct Learning {
  experiment::ExperimentResult result;
  experiment::ExperimentSettings settings;  ///< effective_settings(): gamma and tau0 resolved
  std::size_t horizon = 0;                  ///< the model's H, the cap without max_steps
  std::vector<std::string> past_files;      ///< as given
  std::vector<std::string> past_labels;     ///< the bound policies' labels
  py::object statistics;                    ///< made on first use
};
using LearningHandle = std::shared_ptr<Learning>;

/// One run of a result (rmdp.Run): its arrays keep the whole result alive.
struct RunView {
  LearningHandle learning;
  std::size_t index = 0;
  const experiment::RunResult& run() const { return learning->result.runs[index]; }
};

// The per-episode fields, as EpisodeStatistics declares them: read in place (views of one run)
// or copied into (runs, episodes) matrices, by their offset and their numpy type.
enum class FieldKind { count, real, flag, policy };
struct Field {
  const char* name;
  FieldKind kind;
  std::size_t offset;
};

static_assert(std::is_standard_layout_v<EpisodeStatistics>);
static_assert(sizeof(std::size_t) == sizeof(std::int64_t) && sizeof(bool) == 1);
static_assert(sizeof(agents::PolicyKind) == 1);

#define RMDP_FIELD(name, kind)                                \
  Field {                                                     \
#name, FieldKind::kind, offsetof(EpisodeStatistics, name) \
  }
constexpr Field fields[] = {
    RMDP_FIELD(episode, count),
    RMDP_FIELD(policy, policy),
    RMDP_FIELD(past_index, count),
    RMDP_FIELD(steps, count),
    RMDP_FIELD(total_reward, real),
    RMDP_FIELD(discounted_return, real),
    RMDP_FIELD(goal_reached, flag),
    RMDP_FIELD(truncated, flag),
    RMDP_FIELD(grounding_fallbacks, count),
    RMDP_FIELD(groundings, count),
    RMDP_FIELD(absent_fallbacks, count),
    RMDP_FIELD(concrete_value, real),
    RMDP_FIELD(abstract_value, real),
};
#undef RMDP_FIELD

// Counts are std::size_t, shown as int64 (the same bytes: no count reaches 2^63), so that numpy
// arithmetic with Python ints stays integral.
py::dtype dtype_of(FieldKind kind) {
  switch (kind) {
    case FieldKind::count:
      return py::dtype::of<std::int64_t>();
    case FieldKind::real:
      return py::dtype::of<double>();
    case FieldKind::flag:
      return py::dtype("bool");
    case FieldKind::policy:
      return py::dtype::of<std::uint8_t>();
  }
  return py::dtype::of<double>();
}

/// The policy codes of the `policy` arrays, as PolicyKind numbers them: index -> name.
py::tuple policy_names() {
  return py::make_tuple(agents::to_string(agents::PolicyKind::concrete),
                        agents::to_string(agents::PolicyKind::abstract),
                        agents::to_string(agents::PolicyKind::past));
}

py::dict episode_views(const std::vector<EpisodeStatistics>& episodes, py::handle owner) {
  py::dict views;
  const auto* first = reinterpret_cast<const char*>(episodes.data());
  for (const Field& field : fields)
    views[field.name] = readonly_strided_view(dtype_of(field.kind), first + field.offset,
                                              episodes.size(), sizeof(EpisodeStatistics), owner);
  return views;
}

constexpr std::size_t item_size(FieldKind kind) {
  return kind == FieldKind::flag || kind == FieldKind::policy ? 1 : 8;
}

// The fields of every episode copied in one pass over the runs' records (a pass per field would
// read the whole records once per field: the copy is bound by memory, not by the arithmetic).
template <std::size_t... F>
void copy_fields(const std::vector<experiment::RunResult>& runs,
                 std::array<char*, std::size(fields)>& out, std::index_sequence<F...>) {
  for (const experiment::RunResult& run : runs)
    for (const EpisodeStatistics& e : run.episodes) {
      const auto* record = reinterpret_cast<const char*>(&e);
      ((std::memcpy(out[F], record + fields[F].offset, item_size(fields[F].kind)),
        out[F] += item_size(fields[F].kind)),
       ...);
    }
}

py::dict statistics_matrices(const Learning& learning) {
  const std::vector<experiment::RunResult>& runs = learning.result.runs;
  const auto rows = static_cast<py::ssize_t>(runs.size());
  const auto columns = static_cast<py::ssize_t>(learning.settings.episodes);
  std::vector<py::array> matrices;
  std::array<char*, std::size(fields)> out{};
  for (std::size_t f = 0; f < std::size(fields); ++f) {
    matrices.emplace_back(dtype_of(fields[f].kind), std::vector<py::ssize_t>{rows, columns});
    out[f] = static_cast<char*>(matrices.back().mutable_data());
  }
  {
    py::gil_scoped_release release;
    copy_fields(runs, out, std::make_index_sequence<std::size(fields)>());
  }
  py::dict statistics;
  for (std::size_t f = 0; f < std::size(fields); ++f)
    statistics[fields[f].name] = make_readonly(matrices[f]);
  return statistics;
}

/// Q or Q_ab as a read-only |S| x |A| matrix over the table (without its trace sinks); None for
/// a table the algorithm does not learn.
py::object q_matrix(const learn::QFunction& q, bool learned, py::handle owner) {
  if (!learned) return py::none();
  const auto columns = static_cast<py::ssize_t>(q.num_actions());
  py::array matrix(py::dtype::of<double>(), {static_cast<py::ssize_t>(q.num_states()), columns},
                   {columns * static_cast<py::ssize_t>(sizeof(double)),
                    static_cast<py::ssize_t>(sizeof(double))},
                   q.data(), owner);
  return make_readonly(matrix);
}

bool learns_concrete(Algorithm algorithm) {
  return algorithm != Algorithm::active;
}
bool learns_abstract(Algorithm algorithm) {
  return algorithm != Algorithm::sarsa;
}

Algorithm algorithm_named(const std::string& name) {
  for (const Algorithm algorithm :
       {Algorithm::sarsa, Algorithm::active, Algorithm::passive, Algorithm::s2l})
    if (name == experiment::to_string(algorithm)) return algorithm;
  throw SettingsError(
      "ExperimentSettings::algorithm",
      "must be \"sarsa\", \"active\", \"passive\" or \"s2l\", got \"" + name + "\"");
}

/// The policy files of `past_policies`: a sequence of paths (str or os.PathLike), each existing.
std::vector<std::string> policy_paths(const py::object& past_policies) {
  if (py::isinstance<py::str>(past_policies) || py::isinstance<py::bytes>(past_policies))
    throw py::type_error("past_policies: expected a sequence of policy file paths, got one str");
  std::vector<std::string> paths;
  const py::object fspath = py::module_::import("os").attr("fspath");
  for (const py::handle path : past_policies) {
    paths.push_back(fspath(path).cast<std::string>());
    require_existing(paths.back());
  }
  return paths;
}

py::dict settings_dict(const Learning& learning) {
  const experiment::ExperimentSettings& s = learning.settings;
  const learn::SarsaLambdaParameters& p = s.parameters.sarsa;
  py::dict d;
  d["algorithm"] = experiment::to_string(s.algorithm);
  d["episodes"] = s.episodes;
  d["runs"] = s.runs;
  d["first_run"] = s.first_run;
  d["seed"] = s.seed;
  d["jobs"] = s.jobs;
  d["eval_every"] = s.eval_every;
  d["max_steps"] = s.max_steps.value_or(learning.horizon);
  d["discount"] = *s.discount;  // resolved by effective_settings, as tau0 below
  d["learning_rate"] = p.learning_rate;
  d["trace_decay"] = p.trace_decay;
  d["epsilon"] = p.epsilon;
  d["trace_cutoff"] = p.trace_cutoff;
  d["initial_q"] = p.initial_q;
  d["initial_temperature"] = *s.parameters.initial_temperature;
  d["temperature_step"] = s.parameters.temperature_step;
  d["memory_budget"] = s.memory_budget;
  d["past_policies"] = learning.past_files;
  return d;
}

LearningHandle learn(const py::object& task_or_abstraction_given, const std::string& algorithm,
                     std::size_t episodes, std::size_t runs, std::size_t first_run,
                     std::uint64_t seed, std::size_t jobs, std::size_t eval_every,
                     std::optional<std::size_t> max_steps, std::optional<double> discount,
                     double learning_rate, double trace_decay, double epsilon, double trace_cutoff,
                     double initial_q, std::optional<double> initial_temperature,
                     double temperature_step, std::size_t memory_budget,
                     const py::object& past_policies) {
  experiment::ExperimentSettings settings;
  settings.algorithm = algorithm_named(algorithm);
  settings.episodes = episodes;
  settings.runs = runs;
  settings.first_run = first_run;
  settings.seed = seed;
  settings.jobs = jobs;
  settings.eval_every = eval_every;
  settings.max_steps = max_steps;
  settings.discount = discount;
  learn::SarsaLambdaParameters& p = settings.parameters.sarsa;
  p.learning_rate = learning_rate;
  p.trace_decay = trace_decay;
  p.epsilon = epsilon;
  p.trace_cutoff = trace_cutoff;
  p.initial_q = initial_q;
  settings.parameters.initial_temperature = initial_temperature;
  settings.parameters.temperature_step = temperature_step;
  settings.memory_budget = memory_budget;

  auto learning = std::make_shared<Learning>();
  learning->past_files = policy_paths(past_policies);
  const AbstractionHandle abstraction =
      task_or_abstraction(task_or_abstraction_given, "task_or_abstraction");
  const model::Task& task = abstraction->task()->task();
  learning->horizon = task.model.horizon();
  run_interruptibly([&](const StopCallback& stop) {
    const std::vector<std::filesystem::path> files(learning->past_files.begin(),
                                                   learning->past_files.end());
    const std::vector<agents::PastPolicy> past =
        transfer::load_past_policies(files, abstraction->abstraction(), task.domain_name);
    for (const agents::PastPolicy& policy : past) learning->past_labels.push_back(policy.label());
    learning->settings = experiment::effective_settings(settings, task.model, past.size());
    learning->result =
        experiment::run_experiment(abstraction->abstraction(), settings, past, {}, stop);
  });
  return learning;
}

}  // namespace

void bind_learning(py::module_& m) {
  py::class_<RunView, std::shared_ptr<RunView>>(
      m, "Run",
      "One run of a LearningResult: its number and seed, the learned tables and its episodes "
      "(read-only numpy views of the library's result, which they keep alive).")
      .def_property_readonly("run", [](const RunView& r) { return r.run().run; })
      .def_property_readonly(
          "seed", [](const RunView& r) { return r.run().seed; },
          "The run's seed, derived from the master seed and the run's number.")
      .def_property_readonly(
          "concrete_q",
          [](const py::object& self) {
            const RunView& r = self.cast<const RunView&>();
            return q_matrix(r.run().concrete_q, learns_concrete(r.learning->settings.algorithm),
                            self);
          },
          "Q at the end, |S| x |A| (float64), or None (active abstraction learns none).")
      .def_property_readonly(
          "abstract_q",
          [](const py::object& self) {
            const RunView& r = self.cast<const RunView&>();
            return q_matrix(r.run().abstract_q, learns_abstract(r.learning->settings.algorithm),
                            self);
          },
          "Q_ab at the end, |S_ab| x |A_ab| (float64), or None (Sarsa(lambda) learns none).")
      .def_property_readonly(
          "policy_values",
          [](const py::object& self) {
            const RunView& r = self.cast<const RunView&>();
            return readonly_view(std::span<const double>(r.run().policy_values), self);
          },
          "S2L-RL's W_j at the end, j = 0 (pi_c), 1 (pi_ab), 2.. (past policies); empty for the "
          "other algorithms.")
      .def_property_readonly(
          "policy_counts",
          [](const py::object& self) {
            const RunView& r = self.cast<const RunView&>();
            const std::vector<std::size_t>& counts = r.run().policy_counts;
            return readonly_strided_view(py::dtype::of<std::int64_t>(), counts.data(),
                                         counts.size(), sizeof(std::size_t), self);
          },
          "S2L-RL's number of episodes that followed policy j (int64); empty for the others.")
      .def_property_readonly(
          "episodes",
          [](const py::object& self) {
            return episode_views(self.cast<const RunView&>().run().episodes, self);
          },
          "The run's per-episode statistics: a dict of 1-D arrays, the keys of "
          "LearningResult.statistics.")
      .def("__repr__", [](const RunView& r) {
        return "rmdp.Run(run=" + std::to_string(r.run().run) +
               ", seed=" + std::to_string(r.run().seed) +
               ", episodes=" + std::to_string(r.run().episodes.size()) + ")";
      });

  py::class_<Learning, LearningHandle>(
      m, "LearningResult",
      "What rmdp.learn returns: the effective settings, V*, the runs, and every per-episode "
      "statistic as a (runs, episodes) array.")
      .def_property_readonly(
          "settings", &settings_dict,
          "The settings as the runs used them, by rmdp.learn's keywords: discount and "
          "initial_temperature resolved, max_steps as applied (the task's horizon when not given).")
      .def_property_readonly(
          "optimal_value",
          [](const Learning& l) -> py::object {
            if (!l.result.optimal_value) return py::none();
            return py::float_(*l.result.optimal_value);
          },
          "V* of the task (value iteration) when eval_every > 0, else None.")
      .def_property_readonly("wall_seconds",
                             [](const Learning& l) { return l.result.wall_seconds; })
      .def_property_readonly("total_steps",
                             [](const Learning& l) { return l.result.total_steps(); })
      .def_property_readonly(
          "past_policies", [](const Learning& l) { return l.past_labels; },
          "The past policies' labels, in W_j order 2, 3, ...")
      .def_property_readonly(
          "runs",
          [](const LearningHandle& l) {
            py::list runs;
            for (std::size_t r = 0; r < l->result.runs.size(); ++r)
              runs.append(std::make_shared<RunView>(RunView{l, r}));
            return runs;
          },
          "The runs, in run order (rmdp.Run).")
      .def_property_readonly(
          "statistics",
          [](Learning& l) {
            if (!l.statistics) l.statistics = statistics_matrices(l);
            return l.statistics;
          },
          "Every EpisodeStatistics field as a read-only (runs, episodes) array: counts int64, "
          "returns and values float64 (NaN where not evaluated), flags bool, policy uint8 codes "
          "(policy_names).")
      .def_property_readonly_static(
          "policy_names", [](const py::object&) { return policy_names(); },
          "The names of the policy codes of statistics['policy']: 0 concrete (pi_c), 1 abstract "
          "(pi_ab), 2 past (the past policy statistics['past_index']).")
      .def("__len__", [](const Learning& l) { return l.result.runs.size(); })
      .def("__repr__", [](const Learning& l) {
        return std::string("rmdp.LearningResult(algorithm='") +
               experiment::to_string(l.settings.algorithm) +
               "', runs=" + std::to_string(l.result.runs.size()) +
               ", episodes=" + std::to_string(l.settings.episodes) + ")";
      });

  const experiment::ExperimentSettings defaults;
  const learn::SarsaLambdaParameters& p = defaults.parameters.sarsa;
  m.def("learn", &learn, py::arg("task_or_abstraction"), py::kw_only(),
        py::arg("algorithm") = "s2l", py::arg("episodes") = defaults.episodes,
        py::arg("runs") = defaults.runs, py::arg("first_run") = defaults.first_run,
        py::arg("seed") = defaults.seed, py::arg("jobs") = defaults.jobs,
        py::arg("eval_every") = defaults.eval_every, py::arg("max_steps") = py::none(),
        py::arg("discount") = py::none(), py::arg("learning_rate") = p.learning_rate,
        py::arg("trace_decay") = p.trace_decay, py::arg("epsilon") = p.epsilon,
        py::arg("trace_cutoff") = p.trace_cutoff, py::arg("initial_q") = p.initial_q,
        py::arg("initial_temperature") = py::none(),
        py::arg("temperature_step") = defaults.parameters.temperature_step,
        py::arg("memory_budget") = defaults.memory_budget, py::arg("past_policies") = py::tuple(),
        "Runs `runs` independent runs of `episodes` episodes of the learner `algorithm` "
        "('sarsa': Algorithm 1, 'active': 2, 'passive': 3, 's2l': 4) on a Task (its default "
        "abstraction) or an Abstraction, on `jobs` threads, as `rmdp learn` does; run r is seeded "
        "from (seed, r) only, so the result does not depend on jobs. past_policies are policy "
        "files (S2L-RL only). Releases the GIL; Ctrl-C raises rmdp.Interrupted.");
}

}  // namespace rmdp::python
