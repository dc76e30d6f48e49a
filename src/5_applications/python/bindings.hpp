#pragma once
// The parts of the module rmdp._rmdp, one per source file, each adding its classes and functions
// (module.cpp calls them in this order: a part may use the classes of the parts before it).

#include <pybind11/pybind11.h>

namespace rmdp::python {

/// rmdp.Discrete (spaces.cpp).
void bind_spaces(pybind11::module_& m);
/// rmdp.Domain, rmdp.CompileSettings, rmdp.Task (domain.cpp).
void bind_domain(pybind11::module_& m);
/// rmdp.Environment over a compiled task (environment.cpp).
void bind_environment(pybind11::module_& m);
/// rmdp.Abstraction and rmdp.PartitionReport, its verification (abstraction.cpp).
void bind_abstraction(pybind11::module_& m);
/// rmdp.AbstractEnvironment over (sigma, alpha) (abstract_environment.cpp).
void bind_abstract_environment(pybind11::module_& m);
/// rmdp.evaluate_policy, rmdp.value_iteration and the greedy policies (evaluation.cpp).
void bind_evaluation(pybind11::module_& m);
/// Abstract policy files: save, load, bind as past policies (policy_files.cpp).
void bind_policy_files(pybind11::module_& m);
/// The learners: R runs of Sarsa(lambda), active, passive or S2L-RL (learning.cpp).
void bind_learning(pybind11::module_& m);

}  // namespace rmdp::python
