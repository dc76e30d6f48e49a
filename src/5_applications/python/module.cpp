// The extension module rmdp._rmdp; the package rmdp (rmdp/__init__.py) re-exports it.

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "errors.hpp"
#include "interrupt.hpp"
#include "rmdp/0_base/base/version.hpp"

PYBIND11_MODULE(_rmdp, m) {
  m.doc() =
      "rmdp: reinforcement learning over relational MDPs, with abstraction and transfer (S2L-RL). "
      "See docs/python.md.";
  m.attr("__version__") = rmdp::version();
  m.attr("git_commit") = rmdp::git_commit();
  rmdp::python::bind_errors(m);
  rmdp::python::bind_interrupt(m);
  rmdp::python::bind_spaces(m);
  rmdp::python::bind_domain(m);
  rmdp::python::bind_environment(m);
  rmdp::python::bind_abstraction(m);
  rmdp::python::bind_abstract_environment(m);
  rmdp::python::bind_evaluation(m);
  rmdp::python::bind_policy_files(m);
  rmdp::python::bind_learning(m);
}
