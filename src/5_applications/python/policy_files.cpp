// Abstract policy files (docs/policy-files.md) from Python: rmdp.save_policy writes the policy
// greedy in a Q_ab given as a numpy matrix, rmdp.load_policy reads a file into an
// rmdp.PolicyRecord, rmdp.bind_policy binds one to a task's abstraction as a past policy would be.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "abstraction.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "handles.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"
#include "task_or_abstraction.hpp"
#include "task_parameters.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

/// A file's record (rmdp.PolicyRecord), with the path it was read from.
struct PolicyRecord {
  std::string path;
  transfer::AbstractPolicyRecord record;
};

std::string fspath(const py::handle& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

/// Q_ab of `abstraction` from a numpy float64 matrix |S_ab| x |A_ab| (any strides).
learn::QFunction q_table(const abstraction::Abstraction& abstraction, const py::handle& q_ab) {
  if (!py::isinstance<py::array>(q_ab))
    throw py::type_error("q_ab: expected a numpy array of float64, got " +
                         py::type::of(q_ab).attr("__name__").cast<std::string>());
  const auto array = py::reinterpret_borrow<py::array>(q_ab);
  if (!py::isinstance<py::array_t<double>>(array))
    throw py::type_error("q_ab: expected dtype float64, got " +
                         py::str(array.dtype()).cast<std::string>());
  const std::size_t rows = abstraction.num_abstract_states();
  const std::size_t columns = abstraction.num_abstract_actions();
  if (array.ndim() != 2 || static_cast<std::size_t>(array.shape(0)) != rows ||
      static_cast<std::size_t>(array.shape(1)) != columns) {
    std::string shape;
    for (py::ssize_t d = 0; d < array.ndim(); ++d)
      shape += (d ? ", " : "") + std::to_string(array.shape(d));
    throw py::value_error("q_ab: expected shape (" + std::to_string(rows) + ", " +
                          std::to_string(columns) + ") = (|S_ab|, |A_ab|), got (" + shape + ")");
  }
  const auto values = py::reinterpret_borrow<py::array_t<double>>(array).unchecked<2>();
  learn::QFunction q(rows, columns);
  for (std::size_t sigma = 0; sigma < rows; ++sigma)
    for (std::size_t alpha = 0; alpha < columns; ++alpha)
      q(static_cast<StateId>(sigma), static_cast<ActionId>(alpha)) =
          values(static_cast<py::ssize_t>(sigma), static_cast<py::ssize_t>(alpha));
  return q;
}

/// The source task's parameters to record: `task` (a mapping of names to str, int or float) or
/// else the abstraction's task's own.
std::vector<std::pair<std::string, std::string>> recorded_task(const Abstraction& abstraction,
                                                               const py::object& task) {
  if (task.is_none()) return abstraction.task()->task().parameters;
  if (!py::isinstance<py::dict>(task))
    throw py::type_error("task: expected a dict of task parameters, got " +
                         py::type::of(task).attr("__name__").cast<std::string>());
  return task_assignment(task.cast<py::dict>());
}

py::list states_list(const transfer::AbstractPolicyRecord& record) {
  py::list states;
  for (const transfer::StateEntry& e : record.states) {
    py::list actions;
    for (const transfer::ActionValue& a : e.actions) actions.append(py::make_tuple(a.action, a.q));
    states.append(py::make_tuple(e.state, actions, e.greedy));
  }
  return states;
}

void save_policy(const py::object& path, const py::object& given, const py::object& q_ab,
                 const py::object& task) {
  const std::string file = fspath(path);
  const AbstractionHandle abstraction = task_or_abstraction(given, "abstraction_or_task");
  const learn::QFunction q = q_table(abstraction->abstraction(), q_ab);
  transfer::AbstractPolicyRecord record = transfer::make_policy_record(
      abstraction->abstraction(), q, abstraction->task()->task().domain_name,
      recorded_task(*abstraction, task));
  py::gil_scoped_release release;
  transfer::save_policy_file(record, file);
}

PolicyRecord load_policy(const py::object& path) {
  PolicyRecord loaded{fspath(path), {}};
  require_existing(loaded.path);
  py::gil_scoped_release release;
  loaded.record = transfer::load_policy_file(loaded.path);
  return loaded;
}

py::tuple bind_policy(const py::object& path, const py::object& given) {
  const std::string file = fspath(path);
  require_existing(file);
  const AbstractionHandle abstraction = task_or_abstraction(given, "abstraction_or_task");
  std::optional<transfer::BoundPastPolicy> bound;
  {
    py::gil_scoped_release release;
    bound.emplace(transfer::load_past_policy(file, abstraction->abstraction(),
                                             abstraction->task()->task().domain_name));
  }
  const transfer::BindStatistics& s = bound->statistics;
  py::dict statistics;
  statistics["file_states"] = s.file_states;
  statistics["matched_states"] = s.matched_states;
  statistics["known_states"] = s.known_states;
  statistics["absent_states"] = s.absent_states;
  statistics["dropped_actions"] = s.dropped_actions;
  return py::make_tuple(bound->policy.label(), statistics);
}

}  // namespace

void bind_policy_files(py::module_& m) {
  py::class_<PolicyRecord>(m, "PolicyRecord",
                           "An abstract policy file's content (docs/policy-files.md): the policy "
                           "greedy in Q_ab on one task, keyed by the printed names of sigma and "
                           "alpha.")
      .def_property_readonly("path", [](const PolicyRecord& r) { return r.path; })
      .def_property_readonly("format_version",
                             [](const PolicyRecord& r) { return r.record.format_version; })
      .def_property_readonly("domain", [](const PolicyRecord& r) { return r.record.domain; })
      .def_property_readonly(
          "task",
          [](const PolicyRecord& r) {
            py::dict task;
            for (const auto& [name, value] : r.record.task) task[py::str(name)] = value;
            return task;
          },
          "The source task's parameters, as text.")
      .def_property_readonly(
          "settings",
          [](const PolicyRecord& r) { return abstraction_settings_dict(r.record.settings); },
          "The abstraction settings the policy was learned with, by AbstractionSettings' names.")
      .def_property_readonly(
          "states", [](const PolicyRecord& r) { return states_list(r.record); },
          "Per sigma, in the file's order: (sigma, [(alpha, Q_ab(sigma, alpha)), ...], greedy "
          "alphas).")
      .def("__len__", [](const PolicyRecord& r) { return r.record.states.size(); })
      .def("__repr__", [](const PolicyRecord& r) {
        return "rmdp.PolicyRecord('" + r.path + "', domain='" + r.record.domain +
               "', states=" + std::to_string(r.record.states.size()) + ")";
      });

  m.def("save_policy", &save_policy, py::arg("path"), py::arg("abstraction_or_task"),
        py::arg("q_ab"), py::kw_only(), py::arg("task") = py::none(),
        "Writes the abstract policy greedy in q_ab (float64, |S_ab| x |A_ab|) over the "
        "abstraction (a Task: its default abstraction) to the policy file `path`, atomically, "
        "with the domain's name and the source task's parameters (`task`, a dict, replaces the "
        "task's own).");
  m.def("load_policy", &load_policy, py::arg("path"),
        "Reads and checks a whole policy file: an rmdp.PolicyRecord, or rmdp.PolicyFileError.");
  m.def("bind_policy", &bind_policy, py::arg("path"), py::arg("abstraction_or_task"),
        "Binds a policy file to a task's abstraction by the printed names of sigma and alpha, as "
        "learn(past_policies=...) does: (label, statistics), the statistics a dict of "
        "file_states, matched_states, known_states, absent_states and dropped_actions.");
}

}  // namespace rmdp::python
