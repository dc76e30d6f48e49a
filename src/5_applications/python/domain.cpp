// rmdp.Domain (a domain file read and checked), rmdp.CompileSettings and rmdp.Task (a compiled
// task: sizes, names, A^s, G, R and T as numpy arrays over the model's own storage).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "handles.hpp"
#include "interrupt.hpp"
#include "rmdp/2_front_end/domain/domain_file.hpp"
#include "rmdp/2_front_end/domain/load_task.hpp"
#include "task_parameters.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

/// A domain file read and checked with the default task (rmdp.Domain): its name and parameters,
/// and how to compile a task of it.
struct DomainFile {
  std::string path;
  domain::PpddlInputs ppddl;
  domain::Domain checked;
};

/// rmdp.CompileSettings: domain::TaskSettings under the names of its fields, times in seconds.
struct CompileSettings {
  bool confined = true;
  double time_limit = 5.0;
  std::size_t max_states = domain::CompileOptions{}.max_states;
  std::uint64_t memory_budget = domain::CompileOptions{}.memory_budget;
  std::size_t threads = 1;
  std::size_t memory_limit_bytes = confinement::Settings{}.memory_limit_bytes;
  double wall_clock_limit = 3600.0;
};

std::chrono::milliseconds milliseconds_of(double seconds) {
  // Rounded up, so that a small positive limit does not become 0 ms; a negative or non-finite one
  // is passed on for the library to name.
  if (!std::isfinite(seconds)) return std::chrono::milliseconds(-1);
  return std::chrono::milliseconds(static_cast<long long>(std::ceil(seconds * 1000.0)));
}

domain::TaskSettings task_settings(const CompileSettings& settings) {
  domain::TaskSettings task;
  task.confined = settings.confined;
  task.compile.time_limit = milliseconds_of(settings.time_limit);
  task.compile.max_states = settings.max_states;
  task.compile.memory_budget = settings.memory_budget;
  task.compile.threads = settings.threads;
  task.confinement.confinement.memory_limit_bytes = settings.memory_limit_bytes;
  task.confinement.confinement.wall_clock_limit = milliseconds_of(settings.wall_clock_limit);
  return task;
}

TaskHandle compile_task(const DomainFile& file, const std::optional<CompileSettings>& given,
                        const py::kwargs& parameters) {
  domain::TaskSettings settings = task_settings(given.value_or(CompileSettings{}));
  settings.parameters = task_assignment(parameters);
  settings.ppddl = file.ppddl;
  require_existing(file.path);
  std::optional<domain::CompiledFile> compiled;
  const auto work = [&](const StopCallback& stop) {
    settings.compile.stop = stop;
    compiled.emplace(domain::load_task(file.path, settings));
  };
  if (settings.confined)
    run_interruptibly(work);
  else
    run_interruptibly_here(work);
  return std::make_shared<Task>(std::move(*compiled), file.path);
}

py::dict parameter_dict(const model::Task& task) {
  py::dict parameters;
  for (const auto& [name, value] : task.parameters) parameters[py::str(name)] = value;
  return parameters;
}

const char* kind_name(domain::Parameter::Kind kind) {
  switch (kind) {
    case domain::Parameter::Kind::constant:
      return "constant";
    case domain::Parameter::Kind::number:
      return "number";
    case domain::Parameter::Kind::count:
      return "count";
  }
  return "constant";
}

/// rmdp.Parameter, one task parameter: name, kind, type (constants only) and default.
py::object parameter_object(const domain::Domain& d, const domain::Parameter& p) {
  py::object types = py::module_::import("types");
  py::object type = py::none(), value;
  if (p.kind == domain::Parameter::Kind::constant) {
    type = py::str(d.vocabulary->type(p.type).name);
    value = py::str(d.vocabulary->constant(p.default_value).name);
  } else if (p.kind == domain::Parameter::Kind::count) {
    value = py::int_(static_cast<long long>(p.value));
  } else {
    value = py::float_(p.value);
  }
  return types.attr("SimpleNamespace")(py::arg("name") = p.name,
                                       py::arg("kind") = kind_name(p.kind), py::arg("type") = type,
                                       py::arg("default") = value);
}

std::vector<std::string> atom_names(const model::TabularRmdp& m, StateId s) {
  std::vector<std::string> names;
  for (const AtomId atom : m.state_description(s).atoms())
    names.push_back(m.state_atoms().to_string(atom));
  return names;
}

StateId checked_state(const Task& t, std::int64_t s) {
  if (s < 0 || static_cast<std::uint64_t>(s) >= t.model().num_states())
    throw py::index_error("state " + std::to_string(s) + " is not in 0.." +
                          std::to_string(t.model().num_states() - 1));
  return static_cast<StateId>(s);
}

ActionId checked_action(const Task& t, std::int64_t a) {
  if (a < 0 || static_cast<std::uint64_t>(a) >= t.model().num_actions())
    throw py::index_error("action " + std::to_string(a) + " is not in 0.." +
                          std::to_string(t.model().num_actions() - 1));
  return static_cast<ActionId>(a);
}

}  // namespace

void bind_domain(py::module_& m) {
  py::class_<CompileSettings>(m, "CompileSettings",
                              "How Domain.compile compiles a task: the limits of the search and of "
                              "the confined child process (docs/python.md, \"Domains and tasks\").")
      .def(py::init([](bool confined, double time_limit, std::size_t max_states,
                       std::uint64_t memory_budget, std::size_t threads,
                       std::size_t memory_limit_bytes, double wall_clock_limit) {
             return CompileSettings{confined, time_limit,         max_states,      memory_budget,
                                    threads,  memory_limit_bytes, wall_clock_limit};
           }),
           py::kw_only(), py::arg("confined") = true, py::arg("time_limit") = 5.0,
           py::arg("max_states") = CompileSettings{}.max_states,
           py::arg("memory_budget") = CompileSettings{}.memory_budget, py::arg("threads") = 1,
           py::arg("memory_limit_bytes") = CompileSettings{}.memory_limit_bytes,
           py::arg("wall_clock_limit") = 3600.0)
      .def_readwrite("confined", &CompileSettings::confined,
                     "Compile in a confined child process (the default: the domain's Prolog code "
                     "may not run programs, open sockets or write files).")
      .def_readwrite("time_limit", &CompileSettings::time_limit,
                     "Seconds a single Prolog query may take.")
      .def_readwrite("max_states", &CompileSettings::max_states,
                     "The search stops with an error beyond this many states.")
      .def_readwrite("memory_budget", &CompileSettings::memory_budget,
                     "Bytes the search may need by its estimate (0: no check).")
      .def_readwrite("threads", &CompileSettings::threads,
                     "Threads expanding the frontier, each with a Prolog engine (0: one per core); "
                     "the result does not depend on it.")
      .def_readwrite("memory_limit_bytes", &CompileSettings::memory_limit_bytes,
                     "Address space the confined child may add.")
      .def_readwrite("wall_clock_limit", &CompileSettings::wall_clock_limit,
                     "Seconds the confined child may run.");

  py::class_<DomainFile>(m, "Domain",
                         "A domain file (.rmdp, or PPDDL .pddl/.ppddl with its problem) read and "
                         "checked, without running its Prolog code.")
      .def(py::init([](const std::string& path, std::optional<std::string> problem,
                       std::optional<std::string> problem_name, std::optional<double> discount,
                       std::optional<std::size_t> horizon) {
             DomainFile file;
             file.path = path;
             file.ppddl.problem_file = problem.value_or("");
             file.ppddl.problem_name = problem_name.value_or("");
             file.ppddl.discount = discount;
             file.ppddl.horizon = horizon;
             require_existing(path);
             if (!file.ppddl.problem_file.empty()) require_existing(file.ppddl.problem_file);
             {
               py::gil_scoped_release release;
               file.checked = domain::load_domain(path, file.ppddl);
             }
             return file;
           }),
           py::arg("path"), py::kw_only(), py::arg("problem") = py::none(),
           py::arg("problem_name") = py::none(), py::arg("discount") = py::none(),
           py::arg("horizon") = py::none())
      .def_property_readonly("path", [](const DomainFile& f) { return f.path; })
      .def_property_readonly("name", [](const DomainFile& f) { return f.checked.name; })
      .def_property_readonly(
          "parameters",
          [](const DomainFile& f) {
            py::list parameters;
            for (const domain::Parameter& p : f.checked.parameters)
              parameters.append(parameter_object(f.checked, p));
            return parameters;
          },
          "The task parameters in declaration order: objects with name, kind ('constant', "
          "'number' or 'count'), type (a constant's type, else None) and default.")
      .def("compile", &compile_task, py::arg("settings") = py::none(), py::pos_only(),
           "Compiles the task given by keyword arguments (goal='c4'; a parameter not given keeps "
           "its default) into a Task, by breadth-first search from b0. Releases the GIL; Ctrl-C "
           "raises rmdp.Interrupted.")
      .def("__repr__", [](const DomainFile& f) {
        return "rmdp.Domain('" + f.path + "', name='" + f.checked.name + "')";
      });

  py::class_<Task, TaskHandle>(m, "Task",
                               "A compiled task: the tabular RMDP <S, A, T, R, G, b0> with gamma "
                               "and H, its names, and the predicates an abstraction may observe.")
      .def_property_readonly("path", &Task::path)
      .def_property_readonly("domain_name", [](const Task& t) { return t.task().domain_name; })
      .def_property_readonly(
          "parameters", [](const Task& t) { return parameter_dict(t.task()); },
          "Every task parameter with its effective value, as text.")
      .def_property_readonly("num_states", [](const Task& t) { return t.model().num_states(); })
      .def_property_readonly("num_actions", [](const Task& t) { return t.model().num_actions(); })
      .def_property_readonly("num_pairs", [](const Task& t) { return t.model().num_pairs(); })
      .def_property_readonly("num_transitions",
                             [](const Task& t) { return t.model().num_transitions(); })
      .def_property_readonly("discount", [](const Task& t) { return t.model().discount(); })
      .def_property_readonly("horizon", [](const Task& t) { return t.model().horizon(); })
      .def(
          "state_name",
          [](const Task& t, std::int64_t s) { return t.model().state_name(checked_state(t, s)); },
          py::arg("state"), "The state's description, 'inRoom(r1) ∧ seeDoor(d2)'.")
      .def(
          "describe",
          [](const Task& t, std::int64_t s) { return atom_names(t.model(), checked_state(t, s)); },
          py::arg("state"), "The ground atoms of the state's description, as strings.")
      .def(
          "action_name",
          [](const Task& t, std::int64_t a) { return t.model().action_name(checked_action(t, a)); },
          py::arg("action"), "The ground action, 'goToDoorAppGoal(d2)'.")
      .def_property_readonly("action_names",
                             [](const Task& t) {
                               std::vector<std::string> names;
                               for (ActionId a = 0; a < t.model().num_actions(); ++a)
                                 names.push_back(t.model().action_name(a));
                               return names;
                             })
      .def(
          "allowed_actions",
          [](const TaskHandle& t, std::int64_t s) {
            return readonly_view(t->model().allowed_actions(checked_state(*t, s)), py::cast(t));
          },
          py::arg("state"), "A^s, increasing (uint32, read-only, no copy).")
      .def_property_readonly(
          "goal",
          [](const TaskHandle& t) { return readonly_flags(t->model().goal_flags(), py::cast(t)); },
          "Per state: in G (bool, read-only).")
      .def_property_readonly(
          "terminal",
          [](const TaskHandle& t) { return readonly_flags(t->model().end_flags(), py::cast(t)); },
          "Per state: the episode ends on entering it, a goal or a terminal state (bool).")
      .def_property_readonly(
          "state_rewards",
          [](const TaskHandle& t) {
            return readonly_view(t->model().state_rewards(), py::cast(t));
          },
          "R(s), paid on entering s (float64).")
      .def_property_readonly(
          "initial",
          [](const TaskHandle& t) {
            return readonly_view(t->model().initial_distribution(), py::cast(t));
          },
          "b0 (float64).")
      .def_property_readonly(
          "transitions",
          [](const TaskHandle& t) {
            const model::TabularRmdp& model = t->model();
            const py::object owner = py::cast(t);
            const auto outcomes = model.outcome_table();
            const auto* first = outcomes.data();
            py::object types = py::module_::import("types");
            return types.attr("SimpleNamespace")(
                py::arg("state_indptr") = readonly_view(model.pair_offsets(), owner),
                py::arg("actions") = readonly_view(model.pair_actions(), owner),
                py::arg("indptr") = readonly_view(model.outcome_offsets(), owner),
                py::arg("indices") =
                    readonly_strided_view(py::dtype::of<StateId>(), &first->state, outcomes.size(),
                                          sizeof(model::Outcome), owner),
                py::arg("probabilities") =
                    readonly_strided_view(py::dtype::of<double>(), &first->probability,
                                          outcomes.size(), sizeof(model::Outcome), owner),
                py::arg("rewards") =
                    readonly_strided_view(py::dtype::of<double>(), &first->reward, outcomes.size(),
                                          sizeof(model::Outcome), owner));
          },
          "T in CSR form over the (s, a) pairs, read-only views of the model's storage: the pairs "
          "of state s are state_indptr[s]..state_indptr[s+1], pair p is (s, actions[p]), and its "
          "outcomes are indices/probabilities/rewards[indptr[p]..indptr[p+1]] (rewards: "
          "R(s') + R(s, a, s')).")
      .def_property_readonly("observed_predicates",
                             [](const Task& t) {
                               std::vector<std::string> names;
                               const model::Vocabulary& v = t.model().vocabulary();
                               for (PredicateId p = 0; p < t.task().observed.size(); ++p)
                                 if (t.task().observed[p]) names.push_back(v.predicate(p).name);
                               return names;
                             })
      .def_property_readonly("compile_seconds",
                             [](const Task& t) { return t.file().task.statistics.seconds; })
      .def_property_readonly("memory_bytes", [](const Task& t) { return t.model().memory_bytes(); })
      .def("__repr__", [](const Task& t) {
        return "rmdp.Task(domain='" + t.task().domain_name +
               "', states=" + std::to_string(t.model().num_states()) +
               ", actions=" + std::to_string(t.model().num_actions()) + ")";
      });
}

}  // namespace rmdp::python
