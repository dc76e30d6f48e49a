#pragma once
// Task parameters given from Python: a name and a str, int or float value, written as the domain
// file would spell the value.

#include <pybind11/pybind11.h>

#include <string>

#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::python {

/// The value as text: a str as given, an int or a float as Python prints it (repr, which reads
/// back to the same float). Throws TypeError naming the parameter for a bool or any other type.
std::string parameter_text(const std::string& name, pybind11::handle value);

/// Every (name, value) of `parameters` (keyword arguments, or a dict with str keys), in order.
/// Throws TypeError for a name that is not a str and as parameter_text does.
domain::TaskAssignment task_assignment(const pybind11::dict& parameters);

}  // namespace rmdp::python
