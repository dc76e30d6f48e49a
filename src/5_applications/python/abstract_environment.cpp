// rmdp.AbstractEnvironment: the abstract level of a task as a Gymnasium-style environment over
// (sigma, alpha), the C++ AbstractEnvironment over a TabularEnvironment of the abstraction's task.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "handles.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "spaces.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

using abstraction::AbstractActionSet;

AbstractActionSet action_set_of(const std::string& name) {
  if (name == "sigma_members") return AbstractActionSet::sigma_members;
  if (name == "current_state") return AbstractActionSet::current_state;
  throw SettingsError("AbstractEnvironment::action_set",
                      "must be sigma_members or current_state, got '" + name + "'");
}

const char* action_set_name(AbstractActionSet set) {
  return set == AbstractActionSet::current_state ? "current_state" : "sigma_members";
}

std::size_t horizon_of(std::optional<std::int64_t> max_steps, const model::TabularRmdp& model) {
  if (!max_steps) return model.horizon();
  if (*max_steps < 1)
    throw SettingsError("AbstractEnvironment::max_steps",
                        "must be at least 1, got " + std::to_string(*max_steps));
  return static_cast<std::size_t>(*max_steps);
}

/// rmdp.AbstractEnvironment. The concrete environment is a member, declared before the abstract
/// one that refers to it; the abstraction handle, declared first, keeps the abstraction and its
/// task alive for both.
class AbstractEnv {
 public:
  AbstractEnv(AbstractionHandle abstraction, std::uint64_t seed, const std::string& action_set,
              std::optional<std::int64_t> max_steps)
      : abstraction_(std::move(abstraction)),
        concrete_(abstraction_->task()->model(), seed),
        env_(abstraction_->abstraction(), concrete_, seed, action_set_of(action_set)),
        observation_space_(static_cast<std::int64_t>(env_.num_states())),
        action_space_(static_cast<std::int64_t>(env_.num_actions())) {
    concrete_.set_horizon(horizon_of(max_steps, abstraction_->task()->model()));
    size_mask_cache();
  }

  py::tuple reset(std::optional<std::uint64_t> seed, const std::optional<py::dict>&) {
    const StateId sigma = seed ? env_.reset(*seed) : env_.reset();
    state_ = sigma;
    running_ = true;
    py::dict info;
    info[keys_.action_mask] = mask(sigma);
    info[keys_.ground_state] = py::int_(env_.ground_state());
    return py::make_tuple(sigma, info);
  }

  py::tuple step(py::handle action) {
    const ActionId alpha = alpha_of(action);
    if (!running_)
      raise_invalid_action(
          "AbstractEnvironment.step: no episode is running (before the first reset or after the "
          "episode ended): call reset()");
    const auto allowed = env_.allowed_actions(state_);
    if (std::find(allowed.begin(), allowed.end(), alpha) == allowed.end())
      raise_invalid_action("AbstractEnvironment.step: abstract action " + std::to_string(alpha) +
                           " '" + abstraction().action_name(alpha) +
                           "' is not allowed in the abstract state " + std::to_string(state_) +
                           " '" + abstraction().state_name(state_) + "' (see info['action_mask'])");
    const model::StepResult r = env_.step(alpha);
    state_ = r.state;
    running_ = !r.terminated && !r.truncated;
    py::dict info;
    info[keys_.action_mask] = mask(r.state);
    info[keys_.ground_state] = py::int_(env_.ground_state());
    info[keys_.ground_action] = py::int_(env_.last_grounding().action);
    info[keys_.grounding] = env_.last_grounding().fallback() ? keys_.fallback : keys_.instantiated;
    return py::make_tuple(r.state, r.reward, r.terminated, r.truncated, info);
  }

  const AbstractionHandle& abstraction_handle() const { return abstraction_; }
  const abstraction::Abstraction& abstraction() const { return abstraction_->abstraction(); }
  const abstraction::AbstractEnvironment<model::TabularEnvironment>& env() const { return env_; }
  abstraction::AbstractEnvironment<model::TabularEnvironment>& env() { return env_; }
  std::size_t max_steps() const { return concrete_.horizon(); }
  Discrete& observation_space() { return observation_space_; }
  Discrete& action_space() { return action_space_; }

 private:
  /// An action as Python gives it: an int or a numpy integer scalar; bool, float and str are
  /// TypeErrors, an integer outside A_ab an IndexError.
  ActionId alpha_of(py::handle action) const {
    const auto type_error = [&] {
      throw py::type_error("AbstractEnvironment.step: the abstract action must be an int, got " +
                           py::type::of(action).attr("__name__").cast<std::string>());
    };
    if (py::isinstance<py::bool_>(action)) type_error();
    if (!py::isinstance<py::int_>(action)) {
      if (!py::hasattr(action, "dtype") || !py::hasattr(action, "ndim")) type_error();
      const py::object dtype = action.attr("dtype");
      const std::string kind = dtype.attr("kind").cast<std::string>();
      if ((kind != "i" && kind != "u") || action.attr("ndim").cast<int>() != 0) type_error();
    }
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(action.ptr()));
    if (!index) throw py::error_already_set();
    int overflow = 0;
    const long long value = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow != 0 || value < 0 || static_cast<unsigned long long>(value) >= env_.num_actions())
      throw py::index_error("AbstractEnvironment.step: abstract action " +
                            py::str(index).cast<std::string>() + " is not in 0.." +
                            std::to_string(env_.num_actions() - 1));
    return static_cast<ActionId>(value);
  }

  /// info["action_mask"]: the abstract actions the wrapper allows in sigma, the current abstract
  /// state, as a read-only bool array. It depends on sigma (sigma_members) or on the ground state
  /// (current_state) alone, and is empty once the episode has terminated, so each one is built
  /// once and shared by every info that shows it.
  py::object mask(StateId sigma) {
    if (env_.allowed_actions(sigma).empty()) {
      if (!ended_mask_) ended_mask_ = build_mask(sigma);
      return ended_mask_;
    }
    if (masks_.empty()) return build_mask(sigma);
    py::object& cached =
        masks_[env_.action_set() == AbstractActionSet::sigma_members ? sigma : env_.ground_state()];
    if (!cached) cached = build_mask(sigma);
    return cached;
  }

  py::array build_mask(StateId sigma) const {
    py::array_t<bool> flags(static_cast<py::ssize_t>(env_.num_actions()));
    bool* data = flags.mutable_data();
    std::fill(data, data + env_.num_actions(), false);
    for (const ActionId alpha : env_.allowed_actions(sigma)) data[alpha] = true;
    return make_readonly(flags);
  }

  /// One cache slot per sigma (sigma_members) or ground state (current_state), unless the masks
  /// of all of them could take more than mask_cache_bytes: then each info gets a new mask.
  static constexpr std::size_t mask_cache_bytes = std::size_t{64} << 20;
  void size_mask_cache() {
    const std::size_t slots = env_.action_set() == AbstractActionSet::sigma_members
                                  ? env_.num_states()
                                  : abstraction_->task()->model().num_states();
    constexpr std::size_t array_overhead = 128;  // a numpy array object without its data
    if (slots * (env_.num_actions() + array_overhead) <= mask_cache_bytes) masks_.resize(slots);
  }

  /// The keys and strings of info, interned: a dict lookup with a literal key then compares
  /// pointers.
  struct Keys {
    py::str action_mask = intern("action_mask");
    py::str ground_state = intern("ground_state");
    py::str ground_action = intern("ground_action");
    py::str grounding = intern("grounding");
    py::str instantiated = intern("instantiated");
    py::str fallback = intern("fallback");
    static py::str intern(const char* text) {
      return py::reinterpret_steal<py::str>(PyUnicode_InternFromString(text));
    }
  };

  AbstractionHandle abstraction_;  // first: the environments refer to its model and abstraction
  model::TabularEnvironment concrete_;
  abstraction::AbstractEnvironment<model::TabularEnvironment> env_;
  Discrete observation_space_;
  Discrete action_space_;
  StateId state_ = 0;
  bool running_ = false;
  Keys keys_;
  std::vector<py::object> masks_;
  py::object ended_mask_;
};

}  // namespace

void bind_abstract_environment(py::module_& m) {
  py::class_<AbstractEnv>(
      m, "AbstractEnvironment",
      "The abstract level of a task as a Gymnasium-style environment (duck-typed): observations "
      "are abstract states sigma, actions abstract actions alpha; step(alpha) grounds alpha in the "
      "current ground state (Sections 3.2 and 5.1) and applies it to the task's environment.")
      .def(py::init<AbstractionHandle, std::uint64_t, const std::string&,
                    std::optional<std::int64_t>>(),
           py::arg("abstraction").none(false), py::kw_only(), py::arg("seed") = 0,
           py::arg("action_set") = "sigma_members", py::arg("max_steps") = py::none(),
           "seed drives the ground environment and the groundings until reset(seed) reseeds "
           "both; action_set 'sigma_members' (the abstract actions of sigma, the paper's) or "
           "'current_state' (those instantiable in the current ground state, so grounding never "
           "falls back); max_steps truncates episodes (None: the task's horizon H).")
      .def("reset", &AbstractEnv::reset, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none(),
           "Starts an episode: (sigma, info). reset(seed=s) reseeds the ground environment with s "
           "and the groundings with a seed derived from s, as the C++ AbstractEnvironment; "
           "without a seed the streams continue (the first time: the constructor's seed).")
      .def("step", &AbstractEnv::step, py::arg("action"),
           "Grounds alpha and applies it: (sigma', reward, terminated, truncated, info). alpha "
           "must be allowed by info['action_mask'] (else rmdp.InvalidActionError), and an "
           "episode must be running (else rmdp.InvalidActionError: call reset()).")
      .def_property_readonly("observation_space", &AbstractEnv::observation_space,
                             py::return_value_policy::reference_internal, "Discrete(|S_ab|)")
      .def_property_readonly("action_space", &AbstractEnv::action_space,
                             py::return_value_policy::reference_internal, "Discrete(|A_ab|)")
      .def_property_readonly("abstraction", &AbstractEnv::abstraction_handle)
      .def_property_readonly(
          "ground_state", [](const AbstractEnv& e) { return e.env().ground_state(); },
          "The current ground state s (sigma = abstraction.sigma(s)).")
      .def_property_readonly(
          "action_set", [](const AbstractEnv& e) { return action_set_name(e.env().action_set()); })
      .def_property_readonly("max_steps", &AbstractEnv::max_steps,
                             "Steps after which an episode is truncated.")
      .def_property_readonly(
          "statistics",
          [](const AbstractEnv& e) {
            py::dict d;
            d["instantiated"] = e.env().statistics().instantiated;
            d["fallbacks"] = e.env().statistics().fallbacks;
            return d;
          },
          "How often grounding drew from A_alpha ∩ A^s (instantiated) and fell back to A^s.")
      .def(
          "reset_statistics", [](AbstractEnv& e) { e.env().reset_statistics(); },
          "Sets both counts of statistics to 0.")
      .def_property_readonly("metadata",
                             [](const AbstractEnv&) {
                               py::dict d;
                               d["render_modes"] = py::list();
                               return d;
                             })
      .def_property_readonly("render_mode", [](const AbstractEnv&) { return py::none(); })
      .def_property_readonly("unwrapped", [](py::object self) { return self; })
      .def("close", [](AbstractEnv&) {})
      .def("__repr__", [](const AbstractEnv& e) {
        return "rmdp.AbstractEnvironment(abstract_states=" + std::to_string(e.env().num_states()) +
               ", abstract_actions=" + std::to_string(e.env().num_actions()) + ", action_set='" +
               action_set_name(e.env().action_set()) + "')";
      });
}

}  // namespace rmdp::python
