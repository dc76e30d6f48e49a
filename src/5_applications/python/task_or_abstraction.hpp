#pragma once
// The argument of the functions that work on an abstraction (the learners, the policy files): an
// rmdp.Abstraction, or an rmdp.Task standing for its default abstraction (the paper's).

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "handles.hpp"

namespace rmdp::python {

/// `given` as an abstraction: an rmdp.Abstraction as it is, an rmdp.Task abstracted with the
/// default AbstractionSettings (built without the GIL). Throws TypeError naming `keyword` for
/// anything else.
inline AbstractionHandle task_or_abstraction(const pybind11::handle& given, const char* keyword) {
  if (pybind11::isinstance<Abstraction>(given)) return given.cast<AbstractionHandle>();
  if (pybind11::isinstance<Task>(given)) {
    TaskHandle task = given.cast<TaskHandle>();
    pybind11::gil_scoped_release release;
    return std::make_shared<Abstraction>(std::move(task), abstraction::AbstractionSettings{});
  }
  throw pybind11::type_error(std::string(keyword) +
                             ": expected rmdp.Task or rmdp.Abstraction, got " +
                             pybind11::type::of(given).attr("__name__").cast<std::string>());
}

}  // namespace rmdp::python
