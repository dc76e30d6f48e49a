#include <pybind11/pybind11.h>

#include "bindings.hpp"

namespace py = pybind11;

namespace rmdp::python {

void bind_evaluation(py::module_&) {}

}  // namespace rmdp::python
