#pragma once
// The values a task gives the parameters of a domain (`parameter goal : cell = c4;`): the facts
// param(NAME, VALUE) of its Prolog program and CompiledTask::parameters.

#include <string>
#include <utility>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::domain {

/// Every parameter of `domain`, in declaration order, with its value in `task` (the last
/// assignment of a name wins) or else its default. Throws TaskParameterError for a name the domain
/// declares no parameter of, or a value that is not a constant of the parameter's type.
std::vector<std::pair<std::string, std::string>> resolve_task_parameters(
    const Domain& domain, const TaskAssignment& task);

}  // namespace rmdp::domain
