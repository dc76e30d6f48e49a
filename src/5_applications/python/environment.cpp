// rmdp.Environment: Gymnasium's reset/step, by duck typing, over a compiled task
// (model::TabularEnvironment); the observation is the state index. A learner written in Python
// calls step() in its inner loop, so the 5-tuple and the info dict are built with Python's C API,
// and the action mask is a row of a read-only |S| x |A| bool matrix built once per task.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "handles.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "spaces.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

/// A^s of every state of a task as dense bool rows, all false for the goal and terminal states
/// (the environment allows nothing there): shared by the environments of one task.
struct MaskTable {
  std::size_t num_actions = 0;
  std::vector<std::uint8_t> flags;  // row-major, |S| x |A|
};

/// The largest mask matrix built (bytes); a larger task gets a fresh mask array per step.
std::size_t mask_matrix_limit = std::size_t{64} << 20;
/// The most states whose mask rows an environment keeps (see Environment::rows_).
std::size_t cached_rows_limit = std::size_t{1} << 16;

/// The mask matrix of `task`, built on first use and shared while an environment holds it; null
/// when it would exceed mask_matrix_limit. Called with the GIL held, which guards the cache.
std::shared_ptr<const MaskTable> mask_table_of(const TaskHandle& task,
                                               const model::TabularEnvironment& env) {
  const std::size_t states = env.num_states(), actions = env.num_actions();
  if (actions != 0 && states > mask_matrix_limit / actions) return nullptr;
  struct Entry {
    std::weak_ptr<const Task> task;  // tells a live entry from one of a dead task at this address
    std::weak_ptr<const MaskTable> table;
  };
  static std::unordered_map<const Task*, Entry> cache;
  if (const auto found = cache.find(task.get()); found != cache.end()) {
    const auto owner = found->second.task.lock();
    if (auto table = found->second.table.lock(); table && owner == task) return table;
  }
  std::erase_if(cache, [](const auto& entry) { return entry.second.table.expired(); });
  auto table = std::make_shared<MaskTable>();
  table->num_actions = actions;
  table->flags.assign(states * actions, 0);
  for (StateId s = 0; s < states; ++s)
    for (const ActionId a : env.allowed_actions(s)) table->flags[s * actions + a] = 1;
  cache[task.get()] = Entry{task, table};
  return table;
}

/// Interned keys of the info dict and numpy.integer, made once by bind_environment and kept for
/// the life of the process.
struct Names {
  PyObject* action_mask = nullptr;
  PyObject* not_goal = nullptr;
  PyObject* description = nullptr;
  PyObject* numpy_integer = nullptr;
};
Names names;

PyObject* interned(const char* text) {
  PyObject* name = PyUnicode_InternFromString(text);
  if (name == nullptr) throw py::error_already_set();
  return name;
}

py::object steal(PyObject* object) {
  if (object == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(object);
}

/// A 1-D read-only bool array of `count` bytes at `data`, kept alive by `base`; for data null, a
/// writable array owning fresh uninitialised storage, which the caller fills and marks read-only.
py::array bool_array(std::size_t count, const std::uint8_t* data, py::handle base) {
  const auto& api = py::detail::npy_api::get();
  Py_intptr_t shape[1] = {static_cast<Py_intptr_t>(count)};
  Py_intptr_t strides[1] = {1};
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_BOOL_);
  if (descr == nullptr) throw py::error_already_set();
  // PyArray_NewFromDescr takes the reference to descr; flags 0 makes a view over data read-only.
  auto array = py::reinterpret_steal<py::array>(api.PyArray_NewFromDescr_(
      api.PyArray_Type_, descr, 1, shape, strides, const_cast<std::uint8_t*>(data), 0, nullptr));
  if (!array) throw py::error_already_set();
  if (data != nullptr) {
    if (api.PyArray_SetBaseObject_(array.ptr(), base.inc_ref().ptr()) != 0)
      throw py::error_already_set();
  }
  return array;
}

/// An action given from Python: an int (not a bool) or a numpy integer scalar. A value outside
/// int64 comes back as nullopt, which no task allows.
std::optional<std::int64_t> action_value(py::handle action) {
  PyObject* object = action.ptr();
  if (PyLong_Check(object) && !PyBool_Check(object)) {
    int overflow = 0;
    const long long value = PyLong_AsLongLongAndOverflow(object, &overflow);
    if (overflow != 0) return std::nullopt;
    return value;
  }
  const int is_integer = PyObject_IsInstance(object, names.numpy_integer);
  if (is_integer < 0) throw py::error_already_set();
  if (is_integer == 0)
    throw py::type_error("step: the action must be an int or a numpy integer, got " +
                         py::type::of(action).attr("__name__").cast<std::string>());
  const py::object index = steal(PyNumber_Index(object));
  int overflow = 0;
  const long long value = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0) return std::nullopt;
  return value;
}

std::vector<std::string> atom_names(const model::TabularRmdp& m, StateId s) {
  std::vector<std::string> atoms;
  for (const AtomId atom : m.state_description(s).atoms())
    atoms.push_back(m.state_atoms().to_string(atom));
  return atoms;
}

/// rmdp.Environment: a TabularEnvironment, the task it runs on and what step() shows of it.
class Environment {
 public:
  Environment(const TaskHandle& task, std::uint64_t seed, std::optional<std::int64_t> max_steps,
              bool describe)
      : task_object_(py::cast(task)),  // the caller's rmdp.Task object, which pybind11 finds
        task_(task),
        env_(task_->model(), seed),
        describe_(describe) {
    if (max_steps) {
      if (*max_steps < 1)
        throw SettingsError("Environment::max_steps",
                            "must be at least 1 or None, got " + std::to_string(*max_steps));
      env_.set_horizon(static_cast<std::size_t>(*max_steps));
    }
    masks_ = mask_table_of(task_, env_);
    if (masks_) {
      // The matrix's base is a capsule owning a share of the table, so that every row view keeps
      // the table alive after this environment is gone.
      auto* share = new std::shared_ptr<const MaskTable>(masks_);
      const py::capsule owner(
          share, [](void* p) { delete static_cast<std::shared_ptr<const MaskTable>*>(p); });
      mask_matrix_ = py::array(py::dtype("bool"),
                               {static_cast<py::ssize_t>(env_.num_states()),
                                static_cast<py::ssize_t>(env_.num_actions())},
                               {static_cast<py::ssize_t>(env_.num_actions()), py::ssize_t{1}},
                               masks_->flags.data(), owner);
      make_readonly(mask_matrix_);
      if (env_.num_states() <= cached_rows_limit) rows_.resize(env_.num_states());
    }
    action_space_ = py::cast(Discrete(static_cast<std::int64_t>(env_.num_actions())));
    observation_space_ = py::cast(Discrete(static_cast<std::int64_t>(env_.num_states())));
  }

  py::tuple reset(std::optional<std::uint64_t> seed, const py::object& options) {
    const std::optional<StateId> start = start_of(options);
    StateId s = seed ? env_.reset(*seed) : env_.reset();
    if (start) {
      // b0's draw above is made all the same, so the stream of the steps does not depend on it.
      env_.set_position(*start, 0);
      s = *start;
    }
    started_ = running_ = true;
    py::object info = info_dict(s, false);
    return py::make_tuple(steal(PyLong_FromUnsignedLong(s)), std::move(info));
  }

  py::tuple step(const py::object& action) {
    const std::optional<std::int64_t> a = action_value(action);
    if (!running_) [[unlikely]]
      raise_not_running();
    const StateId s = env_.state();
    if (!a || !allowed(s, *a)) [[unlikely]]
      raise_not_allowed(action, s);
    const model::StepResult r = env_.step(static_cast<ActionId>(*a));
    running_ = !(r.terminated || r.truncated);
    return result(r.state, r.reward, r.terminated, r.truncated, r.not_goal);
  }

  /// The 5-tuple step() returns in the current state, built the same way but without stepping:
  /// the benchmark's bare call (bench/python_step_bench.py).
  py::tuple baseline(const py::object&) { return result(env_.state(), 0.0, false, false, false); }

  py::object mask(StateId s) const {
    const std::size_t actions = env_.num_actions();
    if (!rows_.empty()) {
      py::object& row = rows_[s];
      if (!row) row = bool_array(actions, masks_->flags.data() + s * actions, mask_matrix_);
      return row;
    }
    if (masks_) return bool_array(actions, masks_->flags.data() + s * actions, mask_matrix_);
    py::array fresh = bool_array(actions, nullptr, py::handle());
    auto* flags = static_cast<std::uint8_t*>(fresh.mutable_data());
    std::memset(flags, 0, actions);
    for (const ActionId a : env_.allowed_actions(s)) flags[a] = 1;
    return make_readonly(fresh);
  }

  py::object current_mask() const { return mask(current()); }
  py::array current_allowed() const {
    return readonly_view(env_.allowed_actions(current()), task_object_);
  }
  py::object state() const {
    if (!started_) return py::none();
    return py::int_(env_.state());
  }
  std::size_t steps() const { return env_.steps(); }
  std::size_t max_steps() const { return env_.horizon(); }
  const char* mask_kind() const {
    if (!rows_.empty()) return "cached";
    return masks_ ? "view" : "fresh";
  }
  const py::object& task_object() const { return task_object_; }
  const py::object& action_space() const { return action_space_; }
  const py::object& observation_space() const { return observation_space_; }
  std::vector<std::string> describe(std::int64_t s) const {
    if (s < 0 || static_cast<std::uint64_t>(s) >= env_.num_states())
      throw py::index_error("state " + std::to_string(s) + " is not in 0.." +
                            std::to_string(env_.num_states() - 1));
    return atom_names(task_->model(), static_cast<StateId>(s));
  }
  std::string repr() const {
    return "rmdp.Environment(" + py::repr(task_object_).cast<std::string>() +
           ", max_steps=" + std::to_string(env_.horizon()) + ")";
  }

 private:
  StateId current() const {
    if (!started_) throw Error("the environment has no state before the first reset()");
    return env_.state();
  }

  bool allowed(StateId s, std::int64_t a) const {
    if (a < 0 || static_cast<std::uint64_t>(a) >= env_.num_actions()) return false;
    if (masks_) return masks_->flags[s * masks_->num_actions + static_cast<std::size_t>(a)] != 0;
    for (const ActionId b : env_.allowed_actions(s))
      if (b == a) return true;
    return false;
  }

  py::object info_dict(StateId s, bool not_goal) const {
    py::object info = steal(PyDict_New());
    const py::object flags = mask(s);
    if (PyDict_SetItem(info.ptr(), names.action_mask, flags.ptr()) != 0)
      throw py::error_already_set();
    if (not_goal && PyDict_SetItem(info.ptr(), names.not_goal, Py_True) != 0)
      throw py::error_already_set();
    if (describe_) {
      const py::object atoms = py::cast(atom_names(task_->model(), s));
      if (PyDict_SetItem(info.ptr(), names.description, atoms.ptr()) != 0)
        throw py::error_already_set();
    }
    return info;
  }

  py::tuple result(StateId s, double reward, bool terminated, bool truncated, bool not_goal) const {
    py::object obs = steal(PyLong_FromUnsignedLong(s));
    py::object paid = steal(PyFloat_FromDouble(reward));
    py::object info = info_dict(s, not_goal);
    PyObject* tuple = PyTuple_New(5);
    if (tuple == nullptr) throw py::error_already_set();
    PyTuple_SET_ITEM(tuple, 0, obs.release().ptr());
    PyTuple_SET_ITEM(tuple, 1, paid.release().ptr());
    PyTuple_SET_ITEM(tuple, 2, py::bool_(terminated).release().ptr());
    PyTuple_SET_ITEM(tuple, 3, py::bool_(truncated).release().ptr());
    PyTuple_SET_ITEM(tuple, 4, info.release().ptr());
    return py::reinterpret_steal<py::tuple>(tuple);
  }

  /// reset()'s options: None, or a dict whose only key is "state" (start there instead of b0).
  std::optional<StateId> start_of(py::handle options) const {
    if (options.is_none()) return std::nullopt;
    if (!PyDict_Check(options.ptr()))
      throw py::type_error("reset: options must be a dict or None, got " +
                           py::type::of(options).attr("__name__").cast<std::string>());
    std::optional<StateId> start;
    for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(options)) {
      if (!py::isinstance<py::str>(key) || key.cast<std::string>() != "state")
        throw py::value_error("reset: unknown option " + py::repr(key).cast<std::string>() +
                              " (the only option is 'state')");
      if (!PyLong_Check(value.ptr()) || PyBool_Check(value.ptr()))
        throw py::type_error("reset: options['state'] must be an int, got " +
                             py::type::of(value).attr("__name__").cast<std::string>());
      const long long s = value.cast<long long>();
      if (s < 0 || static_cast<unsigned long long>(s) >= env_.num_states())
        throw py::index_error("reset: options['state'] " + std::to_string(s) + " is not in 0.." +
                              std::to_string(env_.num_states() - 1));
      if (task_->model().is_terminal(static_cast<StateId>(s)))
        throw py::value_error("reset: options['state'] " + std::to_string(s) +
                              " is a goal or terminal state, where no episode can start");
      start = static_cast<StateId>(s);
    }
    return start;
  }

  [[noreturn]] void raise_not_running() const {
    raise_invalid_action(started_ ? "step: the episode has ended (terminated or truncated) in "
                                    "state " +
                                        std::to_string(env_.state()) +
                                        "; call reset() to start a new one"
                                  : "step: no episode is running; call reset() first");
  }

  [[noreturn]] void raise_not_allowed(py::handle action, StateId s) const {
    const model::TabularRmdp& model = task_->model();
    std::string message = "step: action " + py::repr(action).cast<std::string>() +
                          " is not allowed in state " + std::to_string(s) + " '" +
                          model.state_name(s) + "'";
    const auto allowed = env_.allowed_actions(s);
    if (allowed.empty()) {
      message += ", a goal or terminal state (the episode has ended; call reset())";
    } else {
      message += "; allowed:";
      constexpr std::size_t shown = 8;
      for (std::size_t k = 0; k < allowed.size() && k < shown; ++k)
        message += (k == 0 ? " " : ", ") + std::to_string(allowed[k]) + " '" +
                   model.action_name(allowed[k]) + "'";
      if (allowed.size() > shown)
        message += " and " + std::to_string(allowed.size() - shown) + " more";
    }
    raise_invalid_action(message);
  }

  py::object task_object_;  // the rmdp.Task given, so that env.task is it and it stays alive
  TaskHandle task_;         // declared before env_, which refers to its model
  model::TabularEnvironment env_;
  bool describe_;
  bool started_ = false;  // reset() has been called
  bool running_ = false;  // an episode is running: started and not terminated or truncated
  std::shared_ptr<const MaskTable> masks_;
  py::array mask_matrix_;  // masks_ as a read-only (|S|, |A|) array, when masks_ is not null
  // The row view of each state made so far, handed out again: making a view costs about a third
  // of a step (docs/python.md, "Performance"). Only for tasks of up to cached_rows_limit states,
  // to bound what an environment holds.
  mutable std::vector<py::object> rows_;
  py::object action_space_;
  py::object observation_space_;
};

}  // namespace

void bind_environment(py::module_& m) {
  names.action_mask = interned("action_mask");
  names.not_goal = interned("not_goal");
  names.description = interned("description");
  names.numpy_integer = py::object(py::module_::import("numpy").attr("integer")).release().ptr();

  py::class_<Environment> environment(
      m, "Environment",
      "Gymnasium's environment API (by duck typing) over a compiled task: reset() and step(), the "
      "observation is the state index, info['action_mask'] the allowed actions "
      "(docs/python.md, \"Environments\").");
  environment
      .def(py::init<const TaskHandle&, std::uint64_t, std::optional<std::int64_t>, bool>(),
           py::arg("task"), py::kw_only(), py::arg("seed") = 0, py::arg("max_steps") = py::none(),
           py::arg("describe") = false,
           "An environment over `task` (an rmdp.Task, kept alive). `seed` seeds its generator: "
           "the first reset() without a seed starts from it. `max_steps` truncates episodes after "
           "that many steps (None: the task's horizon H). `describe` adds the state's atoms to "
           "info as 'description'.")
      .def("reset", &Environment::reset, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none(),
           "Starts an episode: (obs, info). With a seed, reseeds the generator first; without, "
           "continues its stream. options: None or {'state': s} to start in s instead of a draw "
           "from b0 (the draw is still made).")
      .def("step", &Environment::step, py::arg("action"),
           "Applies the action (an int or numpy integer in A^s): (obs, reward, terminated, "
           "truncated, info). Raises rmdp.InvalidActionError for an action outside A^s and when "
           "no episode is running (before reset(), after terminated or truncated).")
      .def("action_masks", &Environment::current_mask,
           "The current state's action mask, as info['action_mask'] (bool, (num_actions,)).")
      .def("allowed_actions", &Environment::current_allowed,
           "A^s of the current state, increasing (uint32, read-only; empty in a goal or terminal "
           "state).")
      .def("describe", &Environment::describe, py::arg("obs"),
           "The ground atoms of a state's description, as strings.")
      .def(
          "render", [](const Environment&) { return py::none(); }, "Nothing to render: None.")
      .def(
          "close", [](const Environment&) {}, "Nothing to release.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](const Environment&, py::args) { return false; })
      .def_property_readonly("task", &Environment::task_object)
      .def_property_readonly("action_space", &Environment::action_space)
      .def_property_readonly("observation_space", &Environment::observation_space)
      .def_property_readonly("state", &Environment::state,
                             "The current state (None before the first reset()).")
      .def_property_readonly("steps", &Environment::steps, "Steps since the last reset().")
      .def_property_readonly("max_steps", &Environment::max_steps,
                             "The horizon: episodes are truncated after this many steps.")
      .def_property_readonly("unwrapped", [](py::object self) { return self; })
      .def_property_readonly("_mask_kind", &Environment::mask_kind,
                             "How masks are made: 'cached' rows of the matrix, a row 'view' per "
                             "step, or a 'fresh' array per step.")
      .def("__repr__", &Environment::repr);
  py::dict metadata;
  metadata["render_modes"] = py::list();
  environment.attr("metadata") = metadata;
  environment.attr("render_mode") = py::none();
  environment.attr("spec") = py::none();

  m.def(
      "_step_baseline",
      [](Environment& env, const py::object& action) { return env.baseline(action); },
      py::arg("env"), py::arg("action"),
      "The benchmark's bare call: the 5-tuple step() would return in the current state, built "
      "the same way, without stepping.");
  m.def(
      "_set_mask_limits",
      [](std::optional<std::size_t> matrix_bytes, std::optional<std::size_t> cached_states) {
        const py::tuple previous = py::make_tuple(mask_matrix_limit, cached_rows_limit);
        if (matrix_bytes) mask_matrix_limit = *matrix_bytes;
        if (cached_states) cached_rows_limit = *cached_states;
        return previous;
      },
      py::arg("matrix_bytes") = py::none(), py::arg("cached_states") = py::none(),
      "Sets, for environments made later, the largest mask matrix shared (bytes; above it each "
      "step makes a fresh mask) and the most states whose row views an environment keeps (above "
      "it each step makes a view); returns the previous pair. For the tests and the benchmark.");
}

}  // namespace rmdp::python
