#include "task_parameters.hpp"

namespace py = pybind11;

namespace rmdp::python {

std::string parameter_text(const std::string& name, py::handle value) {
  if (py::isinstance<py::bool_>(value))
    throw py::type_error("task parameter " + name + ": expected str, int or float, got bool");
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value))
    return py::repr(value).cast<std::string>();
  throw py::type_error("task parameter " + name + ": expected str, int or float, got " +
                       py::type::of(value).attr("__name__").cast<std::string>());
}

domain::TaskAssignment task_assignment(const py::dict& parameters) {
  domain::TaskAssignment assignment;
  for (const auto& [key, value] : parameters) {
    if (!py::isinstance<py::str>(key)) throw py::type_error("task parameter names must be str");
    const std::string name = key.cast<std::string>();
    assignment.emplace_back(name, parameter_text(name, value));
  }
  return assignment;
}

}  // namespace rmdp::python
