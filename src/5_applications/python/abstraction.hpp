#pragma once
// What other parts of the module share with rmdp.Abstraction (abstraction.cpp).

#include <pybind11/pybind11.h>

#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::python {

/// The settings as the keywords of rmdp.Abstraction take them, so that
/// rmdp.Abstraction(task, **settings) rebuilds an abstraction with them.
pybind11::dict abstraction_settings_dict(const abstraction::AbstractionSettings& settings);

}  // namespace rmdp::python
