// Exact evaluation from Python: V^pi of a policy given as a numpy array (Equation 1), V* and Q* by
// value iteration, the greedy policy of a Q table, MAXPROB and the Bellman residuals that check a
// value function. A policy is accepted in three forms, all turned into the library's
// PairDistribution before any work starts: probabilities per model pair, probabilities per
// (state, action) as a dense matrix, or one action per state.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "handles.hpp"
#include "interrupt.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/eval/goal_probability.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/policy_evaluator.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

using FloatArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// A fresh writable numpy array that owns `values` (moved into it, not copied).
template <class T>
py::array_t<T> owned_array(std::vector<T>&& values) {
  auto heap = std::make_unique<std::vector<T>>(std::move(values));
  const py::capsule owner(heap.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
  std::vector<T>& stored = *heap.release();
  return py::array_t<T>({static_cast<py::ssize_t>(stored.size())},
                        {static_cast<py::ssize_t>(sizeof(T))}, stored.data(), owner);
}

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d > 0) text += ", ";
    text += std::to_string(a.shape(d));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

std::string type_name(py::handle object) {
  return py::type::of(object).attr("__name__").cast<std::string>();
}

/// `object` as a numpy array (np.asarray), or TypeError naming `what`.
py::array array_of(py::handle object, const std::string& what) {
  py::array a = py::array::ensure(object);
  if (!a) throw py::type_error(what + ": expected a numpy array, got " + type_name(object));
  return a;
}

/// A real-valued array (float or integer dtype) of `object` as float64, or TypeError.
FloatArray real_array(py::handle object, const std::string& what) {
  const py::array a = array_of(object, what);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(what + ": expected a float64 array, got dtype " +
                         py::str(a.dtype()).cast<std::string>());
  return FloatArray::ensure(a);
}

/// pi over the pairs from a dense (num_states, num_actions) matrix: its entries in A^s, after
/// checking that no state that is not terminal gives mass to an action outside A^s (which the
/// pair form cannot even express, so it would be lost silently).
eval::PairDistribution from_dense(const model::TabularRmdp& model, const FloatArray& dense) {
  eval::PairDistribution pi(model.num_pairs(), 0.0);
  const auto row_of = [&](StateId s) { return dense.data() + s * model.num_actions(); };
  for (StateId s = 0; s < model.num_states(); ++s) {
    const double* row = row_of(s);
    const auto allowed = model.allowed_actions(s);
    for (std::size_t k = 0; k < allowed.size(); ++k) pi[model.pair_begin(s) + k] = row[allowed[k]];
    if (model.is_terminal(s)) continue;
    std::size_t k = 0;
    for (ActionId a = 0; a < model.num_actions(); ++a) {
      if (k < allowed.size() && allowed[k] == a) {
        ++k;
        continue;
      }
      if (!(row[a] == 0.0))
        throw Error("policy: pi(" + std::to_string(a) + " | " + std::to_string(s) +
                    ") = " + std::to_string(row[a]) + ", but action " + std::to_string(a) +
                    " is not in A^s of state " + std::to_string(s));
    }
  }
  return pi;
}

/// The policy `object` as the library's PairDistribution: float probabilities of shape
/// (num_pairs,) or (num_states, num_actions), or integer actions of shape (num_states,).
eval::PairDistribution policy_of(const model::TabularRmdp& model, py::handle object) {
  const py::array a = array_of(object, "policy");
  const auto num_states = static_cast<py::ssize_t>(model.num_states());
  const auto num_actions = static_cast<py::ssize_t>(model.num_actions());
  const auto num_pairs = static_cast<py::ssize_t>(model.num_pairs());
  const std::string expected = "expected action probabilities of shape (num_pairs,) = (" +
                               std::to_string(num_pairs) + ",) or (num_states, num_actions) = (" +
                               std::to_string(num_states) + ", " + std::to_string(num_actions) +
                               "), or one action per state, of shape (num_states,) = (" +
                               std::to_string(num_states) + ",)";
  const char kind = a.dtype().kind();
  if (kind == 'f') {
    const FloatArray p = FloatArray::ensure(a);
    if (p.ndim() == 1 && p.shape(0) == num_pairs)
      return eval::PairDistribution(p.data(), p.data() + num_pairs);
    if (p.ndim() == 2 && p.shape(0) == num_states && p.shape(1) == num_actions)
      return from_dense(model, p);
    throw py::value_error("policy of shape " + shape_text(a) + " (float): " + expected);
  }
  if (kind == 'i' || kind == 'u') {
    if (a.ndim() != 1 || a.shape(0) != num_states)
      throw py::value_error("policy of shape " + shape_text(a) + " (integer): " + expected);
    const IntArray given = IntArray::ensure(a);
    std::vector<ActionId> actions(model.num_states());
    for (py::ssize_t s = 0; s < num_states; ++s) {
      const std::int64_t action = given.data()[s];
      if (action < 0 || action >= num_actions)
        throw py::index_error("policy: action " + std::to_string(action) + " of state " +
                              std::to_string(s) + " is not in 0.." +
                              std::to_string(num_actions - 1));
      actions[static_cast<std::size_t>(s)] = static_cast<ActionId>(action);
    }
    return eval::deterministic_distribution(model, actions);
  }
  throw py::type_error(
      "policy: expected float64 action probabilities or integer actions, got "
      "dtype " +
      py::str(a.dtype()).cast<std::string>());
}

/// V per state, float64 of shape (num_states,).
std::vector<double> values_of(const model::TabularRmdp& model, py::handle object) {
  const FloatArray v = real_array(object, "values");
  if (v.ndim() != 1 || v.shape(0) != static_cast<py::ssize_t>(model.num_states()))
    throw py::value_error("values of shape " + shape_text(v) +
                          ": expected one value per state, shape (num_states,) = (" +
                          std::to_string(model.num_states()) + ",)");
  return std::vector<double>(v.data(), v.data() + v.shape(0));
}

/// A Q table, float64 of shape (num_states, num_actions), as the learners' QFunction.
learn::QFunction q_function_of(const model::TabularRmdp& model, py::handle object) {
  const FloatArray q = real_array(object, "q");
  if (q.ndim() != 2 || q.shape(0) != static_cast<py::ssize_t>(model.num_states()) ||
      q.shape(1) != static_cast<py::ssize_t>(model.num_actions()))
    throw py::value_error(
        "q of shape " + shape_text(q) + ": expected shape (num_states, num_actions) = (" +
        std::to_string(model.num_states()) + ", " + std::to_string(model.num_actions()) + ")");
  learn::QFunction function(model.num_states(), model.num_actions());
  std::copy(q.data(), q.data() + function.num_entries(), function.data());
  return function;
}

eval::EvaluationMethod method_of(py::handle method) {
  if (py::isinstance<eval::EvaluationMethod>(method)) return method.cast<eval::EvaluationMethod>();
  if (!py::isinstance<py::str>(method))
    throw py::type_error(
        "method: expected 'automatic', 'sparse_lu', 'iterative' or an "
        "rmdp.EvaluationMethod, got " +
        type_name(method));
  const std::string name = method.cast<std::string>();
  if (name == "automatic") return eval::EvaluationMethod::automatic;
  if (name == "sparse_lu") return eval::EvaluationMethod::sparse_lu;
  if (name == "iterative") return eval::EvaluationMethod::iterative;
  throw SettingsError("EvaluationSettings::method",
                      "must be 'automatic', 'sparse_lu' or 'iterative', not '" + name + "'");
}

eval::EvaluationSettings settings_of(py::handle method, std::size_t direct_limit, double tolerance,
                                     std::size_t max_iterations, std::size_t cached_patterns) {
  eval::EvaluationSettings settings;
  settings.method = method_of(method);
  settings.direct_limit = direct_limit;
  settings.tolerance = tolerance;
  settings.max_iterations = max_iterations;
  settings.cached_patterns = cached_patterns;
  return settings;
}

std::vector<double> evaluate(const Task& task, py::handle policy,
                             const eval::EvaluationSettings& settings) {
  const eval::PairDistribution pi = policy_of(task.model(), policy);
  std::vector<double> values;
  run_interruptibly(
      [&](const StopCallback&) { values = eval::evaluate_policy(task.model(), pi, settings); });
  return values;
}

/// rmdp.PolicyEvaluator: an evaluator bound to a task, which reuses the LU's analyses and answers
/// across calls. Calls from several Python threads take turns (the library's evaluator is not
/// safe to share, and the GIL is released while it works).
class Evaluator {
 public:
  Evaluator(TaskHandle task, const eval::EvaluationSettings& settings)
      : task_(std::move(task)), evaluator_(task_->model(), settings) {}

  const TaskHandle& task() const { return task_; }

  std::vector<double> evaluate(const eval::PairDistribution& pi) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return evaluator_.evaluate(pi);
  }

  eval::EvaluationReport last_report() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return evaluator_.last_report();
  }

  eval::EvaluationSettings settings() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return evaluator_.settings();
  }

 private:
  TaskHandle task_;  // declared first: the evaluator refers to its model
  std::mutex mutex_;
  eval::PolicyEvaluator evaluator_;
};

/// A read-only view of a vector member of the result held by `self`, which it keeps alive.
template <class Result, class T>
py::array member_view(py::object self, std::vector<T> Result::*member) {
  const Result& result = self.cast<const Result&>();
  return readonly_view(std::span<const T>(result.*member), self);
}

// The keywords of EvaluationSettings, with the library's defaults.
#define RMDP_EVALUATION_KEYWORDS                                                        \
  py::kw_only(), py::arg("method") = "automatic",                                       \
                 py::arg("direct_limit") = eval::EvaluationSettings{}.direct_limit,     \
                 py::arg("tolerance") = eval::EvaluationSettings{}.tolerance,           \
                 py::arg("max_iterations") = eval::EvaluationSettings{}.max_iterations, \
                 py::arg("cached_patterns") = eval::EvaluationSettings{}.cached_patterns

}  // namespace

void bind_evaluation(py::module_& m) {
  py::enum_<eval::EvaluationMethod>(m, "EvaluationMethod",
                                    "How V^pi is solved: sparse LU up to direct_limit states and "
                                    "iterative above (automatic), or one of them always.")
      .value("automatic", eval::EvaluationMethod::automatic)
      .value("sparse_lu", eval::EvaluationMethod::sparse_lu)
      .value("iterative", eval::EvaluationMethod::iterative);

  py::class_<eval::EvaluationReport>(m, "EvaluationReport",
                                     "What PolicyEvaluator.evaluate did last.")
      .def_readonly("method", &eval::EvaluationReport::method,
                    "The method that produced the answer (sparse_lu or iterative).")
      .def_readonly("pattern_reused", &eval::EvaluationReport::pattern_reused,
                    "sparse_lu: the symbolic analysis of an earlier solve was reused.")
      .def_readonly("answer_reused", &eval::EvaluationReport::answer_reused,
                    "sparse_lu: the answer of an earlier, identical system was returned again.")
      .def_readonly("error_bound", &eval::EvaluationReport::error_bound,
                    "iterative: the guaranteed sup-norm distance to V^pi; 0 for sparse_lu.")
      .def_readonly("iterations", &eval::EvaluationReport::iterations,
                    "iterative: Krylov iterations plus Gauss-Seidel sweeps.");

  m.def(
      "evaluate_policy",
      [](const TaskHandle& task, py::handle policy, py::handle method, std::size_t direct_limit,
         double tolerance, std::size_t max_iterations, std::size_t cached_patterns) {
        const auto settings =
            settings_of(method, direct_limit, tolerance, max_iterations, cached_patterns);
        return owned_array(evaluate(*task, policy, settings));
      },
      py::arg("task"), py::arg("policy"), RMDP_EVALUATION_KEYWORDS,
      "Exact V^pi of Equation (1) per state (float64, num_states), 0 in goal and terminal "
      "states. policy: action probabilities per pair (num_pairs,) in the order of "
      "task.transitions.actions, or per (state, action) (num_states, num_actions) with 0 outside "
      "A^s, or one action per state (integer, num_states). Releases the GIL.");

  m.def(
      "policy_value",
      [](const TaskHandle& task, py::handle policy, py::handle method, std::size_t direct_limit,
         double tolerance, std::size_t max_iterations, std::size_t cached_patterns) {
        const auto settings =
            settings_of(method, direct_limit, tolerance, max_iterations, cached_patterns);
        return eval::initial_value(task->model(), evaluate(*task, policy, settings));
      },
      py::arg("task"), py::arg("policy"), RMDP_EVALUATION_KEYWORDS,
      "The scalar V^pi = sum_s b0(s) V^pi(s) of Equation (1); policy as in evaluate_policy.");

  py::class_<Evaluator>(
      m, "PolicyEvaluator",
      "Exact V^pi of many policies of one task: keeps the LU's symbolic analyses, "
      "factors and last answers (cached_patterns of them) between calls.")
      .def(py::init([](TaskHandle task, py::handle method, std::size_t direct_limit,
                       double tolerance, std::size_t max_iterations, std::size_t cached_patterns) {
             return std::make_unique<Evaluator>(
                 std::move(task),
                 settings_of(method, direct_limit, tolerance, max_iterations, cached_patterns));
           }),
           py::arg("task"), RMDP_EVALUATION_KEYWORDS)
      .def(
          "evaluate",
          [](Evaluator& self, py::handle policy) {
            const eval::PairDistribution pi = policy_of(self.task()->model(), policy);
            std::vector<double> values;
            run_interruptibly([&](const StopCallback&) { values = self.evaluate(pi); });
            return owned_array(std::move(values));
          },
          py::arg("policy"), "V^pi per state, as rmdp.evaluate_policy; releases the GIL.")
      .def_property_readonly("task", &Evaluator::task)
      .def_property_readonly("last_report", &Evaluator::last_report)
      .def_property_readonly("method", [](Evaluator& self) { return self.settings().method; })
      .def_property_readonly("tolerance",
                             [](Evaluator& self) { return self.settings().tolerance; });

  m.def(
      "bellman_residual",
      [](const TaskHandle& task, py::handle policy, py::handle values) {
        const eval::PairDistribution pi = policy_of(task->model(), policy);
        const std::vector<double> v = values_of(task->model(), values);
        double residual = 0.0;
        run_interruptibly(
            [&](const StopCallback&) { residual = eval::bellman_residual(task->model(), pi, v); });
        return residual;
      },
      py::arg("task"), py::arg("policy"), py::arg("values"),
      "max_s |R_pi(s) + gamma (P_pi V)(s) - V(s)| over the states that are not terminal (and "
      "|V(s)| in those): 0 for V = V^pi up to rounding.");

  py::class_<eval::ValueIterationResult>(m, "ValueIterationResult",
                                         "V*, Q* and a greedy optimal policy of a task.")
      .def_property_readonly(
          "values",
          [](py::object self) {
            return member_view(std::move(self), &eval::ValueIterationResult::values);
          },
          "V*(s) per state (float64, read-only); 0 in goal and terminal states.")
      .def_property_readonly(
          "pair_values",
          [](py::object self) {
            return member_view(std::move(self), &eval::ValueIterationResult::pair_values);
          },
          "Q*(s, a) per pair, in the order of task.transitions.actions (float64, read-only).")
      .def_property_readonly(
          "policy",
          [](py::object self) {
            return member_view(std::move(self), &eval::ValueIterationResult::policy);
          },
          "A greedy action per state, the first maximiser of Q* (uint32, read-only; 0 in goal "
          "and terminal states): a deterministic policy for evaluate_policy.")
      .def_readonly("residual", &eval::ValueIterationResult::residual,
                    "The sup-norm of the last change ||V_k - V_{k-1}||.")
      .def_readonly("error_bound", &eval::ValueIterationResult::error_bound,
                    "||V_k - V*|| <= error_bound = gamma / (1 - gamma) * residual.")
      .def_readonly("iterations", &eval::ValueIterationResult::iterations);

  m.def(
      "value_iteration",
      [](const TaskHandle& task, double tolerance, std::size_t max_iterations) {
        std::optional<eval::ValueIterationResult> result;
        run_interruptibly([&](const StopCallback&) {
          result.emplace(eval::value_iteration(task->model(), tolerance, max_iterations));
        });
        return std::move(*result);
      },
      py::arg("task"), py::kw_only(), py::arg("tolerance") = 1e-12,
      py::arg("max_iterations") = 1000000,
      "V*, Q* and a greedy policy by value iteration, until gamma / (1 - gamma) ||V_k - V_{k-1}|| "
      "<= tolerance; rmdp.Error when max_iterations come first. Releases the GIL.");

  m.def(
      "optimal_value",
      [](const TaskHandle& task, double tolerance, std::size_t max_iterations) {
        double value = 0.0;
        run_interruptibly([&](const StopCallback&) {
          value = eval::initial_value(
              task->model(),
              eval::value_iteration(task->model(), tolerance, max_iterations).values);
        });
        return value;
      },
      py::arg("task"), py::kw_only(), py::arg("tolerance") = 1e-12,
      py::arg("max_iterations") = 1000000, "V* = sum_s b0(s) V*(s), by value_iteration.");

  m.def(
      "bellman_optimality_residual",
      [](const TaskHandle& task, py::handle values) {
        const std::vector<double> v = values_of(task->model(), values);
        double residual = 0.0;
        run_interruptibly([&](const StopCallback&) {
          residual = eval::bellman_optimality_residual(task->model(), v);
        });
        return residual;
      },
      py::arg("task"), py::arg("values"),
      "max_s |max_a (R + gamma P V)(s, a) - V(s)|: 0 for V = V* up to rounding.");

  m.def(
      "greedy_policy",
      [](const TaskHandle& task, py::handle q) {
        const learn::QFunction function = q_function_of(task->model(), q);
        return owned_array(agents::greedy_distribution(task->model(), function));
      },
      py::arg("task"), py::arg("q"),
      "pi(s) = argmax over A^s of q[s, :], ties uniform, as probabilities per pair (float64, "
      "num_pairs); q is a (num_states, num_actions) table whose entries outside A^s are ignored.");

  py::class_<eval::GoalProbabilityResult>(m, "GoalProbabilityResult",
                                          "MAXPROB: the largest probability of reaching a goal.")
      .def_property_readonly(
          "probabilities",
          [](py::object self) {
            return member_view(std::move(self), &eval::GoalProbabilityResult::probabilities);
          },
          "P*(s) per state (float64, read-only): 1 in goals, 0 in the other terminal states.")
      .def_readonly("from_initial", &eval::GoalProbabilityResult::from_initial,
                    "sum_s b0(s) P*(s).")
      .def_readonly("last_change", &eval::GoalProbabilityResult::last_change)
      .def_readonly("iterations", &eval::GoalProbabilityResult::iterations);

  m.def(
      "max_goal_probability",
      [](const TaskHandle& task, double tolerance, std::size_t max_iterations) {
        std::optional<eval::GoalProbabilityResult> result;
        run_interruptibly([&](const StopCallback&) {
          result.emplace(eval::max_goal_probability(task->model(), tolerance, max_iterations));
        });
        return std::move(*result);
      },
      py::arg("task"), py::kw_only(), py::arg("tolerance") = 1e-12,
      py::arg("max_iterations") = 10'000'000,
      "P*(s), the largest probability over all policies of ever reaching a goal, by undiscounted "
      "Gauss-Seidel value iteration from below; rmdp.Error when max_iterations come first.");
}

#undef RMDP_EVALUATION_KEYWORDS

}  // namespace rmdp::python
