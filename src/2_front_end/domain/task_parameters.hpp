#pragma once
// The values a task gives the parameters of a domain (`parameter goal : cell = c4;`,
// `parameter slip : number = 0.25;`, `parameter n : count = 4;`): how a value is read, the facts
// param(NAME, VALUE) of its Prolog program and CompiledTask::parameters.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::domain {

/// The largest value of a count parameter (a domain holds at most max_constants constants).
inline constexpr std::uint64_t max_count = max_constants;

/// A finite decimal number as the grammar writes it ("0.25", "-1", "1e-3", "+2"), or nullopt.
std::optional<double> parse_number(const std::string& text);
/// Digits only, at most max_count, or nullopt.
std::optional<std::uint64_t> parse_count(const std::string& text);
/// The value of a number parameter as Prolog reads a float: "0.25", "1.0", "1.0e-05".
std::string number_text(double value);

/// The task's value of `name` (the last assignment of it), or nullptr.
const std::string* task_value(const TaskAssignment& task, const std::string& name);

/// Throws TaskParameterError for an assignment of `name`, which is not among `declared`, the
/// parameters of the domain `domain`.
[[noreturn]] void throw_unknown_parameter(const std::string& domain,
                                          const std::vector<std::string>& declared,
                                          const std::string& name, const std::string& value);

/// Every parameter of `domain`, in declaration order, with its value in `task` (the last
/// assignment of a name wins) or else its default; number and count parameters with the value the
/// domain was checked with. Throws TaskParameterError for a name the domain declares no parameter
/// of, a value that is not a constant of the parameter's type, and a number or count value that
/// is not one, or differs from the one the domain was checked with.
std::vector<std::pair<std::string, std::string>> resolve_task_parameters(
    const Domain& domain, const TaskAssignment& task);

}  // namespace rmdp::domain
