#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/core/tabular_rmdp.hpp"
#include "rmdp/domain/domain.hpp"

namespace rmdp::domain {

/// `--task name=value` assignments, in command-line order.
using TaskAssignment = std::vector<std::pair<std::string, std::string>>;

/// Parses "name=value" (throws rmdp::Error naming the flag when there is no '=').
std::pair<std::string, std::string> parse_task_flag(const std::string& flag);

struct CompileOptions {
  std::chrono::milliseconds time_limit{5000};  ///< per Prolog query
  std::size_t max_states = 5'000'000;  ///< the breadth-first search stops with an error beyond
};

/// What the compilation did, for `rmdp check` and the benchmark.
struct CompileStatistics {
  std::size_t states = 0;
  std::size_t ground_actions = 0;
  std::size_t pairs = 0;
  std::size_t transitions = 0;
  std::size_t constraint_checks = 0;  ///< states x constraints
  double seconds = 0.0;
};

/// A domain compiled for one task: the tabular RMDP over the states reachable from b0, with the
/// observed predicates (the description abstraction uses) and the effective task parameters.
struct CompiledTask {
  std::string domain_name;
  std::vector<std::pair<std::string, std::string>>
      parameters;  ///< every parameter, effective value
  core::TabularRmdp model;
  std::vector<bool> observed;  ///< per PredicateId
  CompileStatistics statistics;
};

/// Compiles a task of a checked domain into a TabularRmdp (Section 2) by breadth-first search from
/// b0 through the embedded Prolog engine: each state's fluents are asserted, its derived atoms,
/// allowed actions, outcomes, reward, goal test and constraint violations are read back in one
/// query, and identical outcomes are merged. Prolog is used only here, never while learning.
/// Throws rmdp::Error naming the flag for a bad task assignment (unknown parameter, a value that is
/// not a constant of its type); DomainError (outcome probabilities not summing to 1, a violated
/// constraint with the state, an ill-typed computed atom, an empty state space) or kb::Error
/// (Prolog syntax, sandbox, time or stack limit), each naming file and line.
CompiledTask compile(const Domain& domain, const TaskAssignment& task = {},
                     const CompileOptions& options = {});

}  // namespace rmdp::domain
