// rmdp.Abstraction (the abstraction of a task: sigma, alpha, S_sigma, A_alpha, names, groundings)
// and rmdp.PartitionReport (its verification against the semantics of Section 3).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "abstraction.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "handles.hpp"
#include "interrupt.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

using abstraction::AbstractActionId;
using abstraction::AbstractionSettings;
using abstraction::AbstractStateId;

/// An enum setting given by its name; any other name is a SettingsError naming `setting`.
template <class T>
T enum_setting(const std::string& name, std::optional<T> (*from_name)(std::string_view),
               const char* setting, const char* names) {
  const std::optional<T> value = from_name(name);
  if (!value)
    throw SettingsError(setting, std::string("must be ") + names + ", got '" + name + "'");
  return *value;
}

std::optional<abstraction::VerifyMethod> verify_method_from_name(std::string_view name) {
  for (const auto method :
       {abstraction::VerifyMethod::automatic, abstraction::VerifyMethod::enumerate,
        abstraction::VerifyMethod::structural})
    if (name == abstraction::to_string(method)) return method;
  return std::nullopt;
}

/// One entry of explore_except: "predicate:action" or a (predicate, action) pair.
abstraction::ExploreExclusion exclusion_of(py::handle item) {
  if (py::isinstance<py::str>(item)) {
    const std::string text = item.cast<std::string>();
    const auto exclusion = abstraction::explore_exclusion_from_string(text);
    if (!exclusion)
      throw SettingsError("AbstractionSettings::explore_except",
                          "must be PREDICATE:ACTION, got '" + text + "'");
    return *exclusion;
  }
  if ((py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) && py::len(item) == 2) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
    if (py::isinstance<py::str>(pair[0]) && py::isinstance<py::str>(pair[1]))
      return {pair[0].cast<std::string>(), pair[1].cast<std::string>()};
  }
  throw py::type_error(
      "explore_except: expected 'predicate:action' strings or (predicate, action) pairs, got " +
      py::repr(item).cast<std::string>());
}

std::vector<abstraction::ExploreExclusion> exclusions_of(const py::iterable& items) {
  if (py::isinstance<py::str>(items))
    throw py::type_error(
        "explore_except: expected a list of 'predicate:action' strings, got a str");
  std::vector<abstraction::ExploreExclusion> exclusions;
  for (const py::handle item : items) exclusions.push_back(exclusion_of(item));
  return exclusions;
}

AbstractionSettings settings_of(std::optional<std::vector<std::string>> abstracted_types,
                                std::vector<std::string> left_out_predicates,
                                std::vector<std::string> explore_by, bool explore_all,
                                const py::iterable& explore_except, const std::string& semantics,
                                const std::string& substitution,
                                const std::string& action_variables) {
  AbstractionSettings s;
  s.abstracted_types = std::move(abstracted_types);
  s.left_out_predicates = std::move(left_out_predicates);
  s.explore_by = std::move(explore_by);
  s.explore_all = explore_all;
  s.explore_except = exclusions_of(explore_except);
  s.semantics = enum_setting(semantics, abstraction::semantics_from_name,
                             "AbstractionSettings::semantics", "variant or core");
  s.substitution = enum_setting(substitution, abstraction::substitution_from_name,
                                "AbstractionSettings::substitution", "plain or injective");
  s.action_variables = enum_setting(action_variables, abstraction::action_variables_from_name,
                                    "AbstractionSettings::action_variables", "fresh or linked");
  return s;
}

}  // namespace

py::dict abstraction_settings_dict(const AbstractionSettings& s) {
  py::dict d;
  d["abstracted_types"] = s.abstracted_types ? py::cast(*s.abstracted_types) : py::none();
  d["left_out_predicates"] = s.left_out_predicates;
  d["explore_by"] = s.explore_by;
  d["explore_all"] = s.explore_all;
  std::vector<std::string> except;
  for (const auto& exclusion : s.explore_except)
    except.push_back(abstraction::to_string(exclusion));
  d["explore_except"] = except;
  d["semantics"] = abstraction::to_string(s.semantics);
  d["substitution"] = abstraction::to_string(s.substitution);
  d["action_variables"] = abstraction::to_string(s.action_variables);
  return d;
}

namespace {

std::string range_text(std::size_t size) {
  return size == 0 ? std::string("(there are none)") : "0.." + std::to_string(size - 1);
}

StateId checked_state(const abstraction::Abstraction& abs, std::int64_t s) {
  if (s < 0 || static_cast<std::uint64_t>(s) >= abs.num_states())
    throw py::index_error("state " + std::to_string(s) + " is not in " +
                          range_text(abs.num_states()));
  return static_cast<StateId>(s);
}

ActionId checked_action(const abstraction::Abstraction& abs, std::int64_t a) {
  if (a < 0 || static_cast<std::uint64_t>(a) >= abs.num_actions())
    throw py::index_error("action " + std::to_string(a) + " is not in " +
                          range_text(abs.num_actions()));
  return static_cast<ActionId>(a);
}

AbstractStateId checked_sigma(const abstraction::Abstraction& abs, std::int64_t sigma) {
  if (sigma < 0 || static_cast<std::uint64_t>(sigma) >= abs.num_abstract_states())
    throw py::index_error("abstract state " + std::to_string(sigma) + " is not in " +
                          range_text(abs.num_abstract_states()));
  return static_cast<AbstractStateId>(sigma);
}

AbstractActionId checked_alpha(const abstraction::Abstraction& abs, std::int64_t alpha) {
  if (alpha < 0 || static_cast<std::uint64_t>(alpha) >= abs.num_abstract_actions())
    throw py::index_error("abstract action " + std::to_string(alpha) + " is not in " +
                          range_text(abs.num_abstract_actions()));
  return static_cast<AbstractActionId>(alpha);
}

/// Linked abstract actions have no alpha per ground action: a ValueError saying what to call.
void require_fresh(const abstraction::Abstraction& abs, const char* what) {
  if (abs.linked())
    throw py::value_error(std::string(what) +
                          ": linked abstract actions (action_variables='linked') depend on the "
                          "state the action is taken in: use alpha(s, a) or pair_map");
}

const char* grounding_name(abstraction::GroundingCase kind) {
  return kind == abstraction::GroundingCase::fallback ? "fallback" : "instantiated";
}

/// rmdp.PartitionReport: the report and the abstraction it describes.
struct Report {
  AbstractionHandle abstraction;
  abstraction::PartitionReport report;
};

using ReportHandle = std::shared_ptr<Report>;

template <class T>
py::array ids_array(const std::vector<T>& ids, const ReportHandle& owner) {
  return readonly_view(std::span<const T>(ids), py::cast(owner));
}

ReportHandle verify(const AbstractionHandle& handle, const std::string& method,
                    std::size_t max_enumerated_substitutions, std::size_t max_quotients) {
  abstraction::VerifyOptions options;
  options.method = enum_setting(method, verify_method_from_name, "VerifyOptions::method",
                                "automatic, enumerate or structural");
  options.max_enumerated_substitutions = max_enumerated_substitutions;
  options.max_quotients = max_quotients;
  auto report = std::make_shared<Report>();
  report->abstraction = handle;
  run_interruptibly([&](const StopCallback&) {
    report->report = abstraction::verify_partition(handle->abstraction(), options);
  });
  return report;
}

void bind_report(py::module_& m) {
  py::class_<Report, ReportHandle>(
      m, "PartitionReport",
      "The verdict of Abstraction.verify(): S_sigma computed from the semantics of Section 3 (not "
      "from the map), checked to cover S, be pairwise disjoint, non-empty and agree with the map.")
      .def_property_readonly("is_partition",
                             [](const Report& r) { return r.report.is_partition(); })
      .def_property_readonly("covers", [](const Report& r) { return r.report.covers(); })
      .def_property_readonly("disjoint", [](const Report& r) { return r.report.disjoint(); })
      .def_property_readonly("non_empty", [](const Report& r) { return r.report.non_empty(); })
      .def_property_readonly("agrees_with_map",
                             [](const Report& r) { return r.report.agrees_with_map(); })
      .def_property_readonly(
          "members",
          [](const ReportHandle& r) {
            py::list members;
            for (const auto& states : r->report.members) members.append(ids_array(states, r));
            return members;
          },
          "S_sigma per sigma, from the semantics, increasing (uint32, read-only).")
      .def_property_readonly(
          "uncovered", [](const ReportHandle& r) { return ids_array(r->report.uncovered, r); },
          "The states in no S_sigma.")
      .def_property_readonly(
          "overlaps",
          [](const Report& r) {
            py::list overlaps;
            for (const auto& o : r.report.overlaps)
              overlaps.append(py::make_tuple(o.state, py::cast(o.sigmas)));
            return overlaps;
          },
          "The states in several S_sigma: (state, [sigma, ...]) with the sigmas increasing.")
      .def_property_readonly(
          "misassigned", [](const ReportHandle& r) { return ids_array(r->report.misassigned, r); },
          "The states in exactly one S_sigma that is not the map's.")
      .def_property_readonly(
          "empty", [](const ReportHandle& r) { return ids_array(r->report.empty, r); },
          "The sigmas whose S_sigma is empty.")
      .def_property_readonly(
          "not_cores", [](const ReportHandle& r) { return ids_array(r->report.not_cores, r); },
          "Core semantics: the sigmas that are not cores.")
      .def_property_readonly(
          "semantics", [](const Report& r) { return abstraction::to_string(r.report.semantics); })
      .def_property_readonly(
          "substitution",
          [](const Report& r) { return abstraction::to_string(r.report.substitution); })
      .def_property_readonly(
          "method", [](const Report& r) { return abstraction::to_string(r.report.method); },
          "The method used: 'enumerate' or 'structural'.")
      .def_property_readonly(
          "substitutions", [](const Report& r) { return r.report.substitutions; },
          "enumerate: the substitutions enumerated.")
      .def_property_readonly(
          "groundings_outside", [](const Report& r) { return r.report.groundings_outside; },
          "enumerate: the groundings that are not states of S.")
      .def_property_readonly(
          "tests", [](const Report& r) { return r.report.tests; },
          "structural: the isomorphism / equivalence tests.")
      .def_property_readonly(
          "quotients", [](const Report& r) { return r.report.quotients; },
          "structural: the quotients of sigmas tested.")
      .def_property_readonly(
          "matched_sigmas", [](const Report& r) { return r.report.matched_sigmas; },
          "structural: the sigmas matched against candidate states.")
      .def_property_readonly(
          "counterexample", [](const Report& r) { return r.report.counterexample; },
          "The smallest counterexample with its sigmas and substitutions; '' for a partition.")
      .def(
          "describe",
          [](const Report& r) {
            return abstraction::describe(r.report, r.abstraction->abstraction());
          },
          "The verdict as `rmdp abstract --verify` prints it.")
      .def("__repr__", [](const Report& r) {
        return std::string("rmdp.PartitionReport(is_partition=") +
               (r.report.is_partition() ? "True" : "False") + ", method='" +
               abstraction::to_string(r.report.method) + "')";
      });
}

}  // namespace

void bind_abstraction(py::module_& m) {
  bind_report(m);
  const AbstractionSettings defaults;
  const abstraction::VerifyOptions verify_defaults;

  py::class_<Abstraction, AbstractionHandle>(
      m, "Abstraction",
      "The abstraction of a task (Section 3): every ground state s has its abstract state sigma, "
      "every ground action a (fresh mode) or pair (s, a) (linked mode) its abstract action alpha. "
      "The keywords are AbstractionSettings' fields; the defaults are the paper's abstraction.")
      .def(py::init([](const TaskHandle& task, std::optional<std::vector<std::string>> types,
                       std::vector<std::string> left_out, std::vector<std::string> explore_by,
                       bool explore_all, const py::iterable& explore_except,
                       const std::string& semantics, const std::string& substitution,
                       const std::string& action_variables) {
             const AbstractionSettings settings = settings_of(
                 std::move(types), std::move(left_out), std::move(explore_by), explore_all,
                 explore_except, semantics, substitution, action_variables);
             AbstractionHandle handle;
             run_interruptibly([&](const StopCallback&) {
               handle = std::make_shared<Abstraction>(task, settings);
             });
             return handle;
           }),
           py::arg("task").none(false), py::kw_only(), py::arg("abstracted_types") = py::none(),
           py::arg("left_out_predicates") = std::vector<std::string>{},
           py::arg("explore_by") = std::vector<std::string>{}, py::arg("explore_all") = false,
           py::arg("explore_except") = py::list(),
           py::arg("semantics") = abstraction::to_string(defaults.semantics),
           py::arg("substitution") = abstraction::to_string(defaults.substitution),
           py::arg("action_variables") = abstraction::to_string(defaults.action_variables),
           "Abstracts the task over its observed predicates. abstracted_types: the types whose "
           "constants become variables (None: all; [] none); left_out_predicates: state "
           "predicates dropped from the description; explore_by, explore_all, explore_except "
           "('predicate:action' or (predicate, action)): which abstract actions a sigma explores; "
           "semantics 'variant' | 'core'; substitution 'plain' | 'injective' (verification "
           "only); action_variables 'fresh' | 'linked'. Bad settings raise rmdp.SettingsError "
           "naming the keyword. Releases the GIL.")
      .def_property_readonly("task", &Abstraction::task, "The task abstracted (kept alive).")
      .def_property_readonly(
          "settings",
          [](const Abstraction& a) {
            return abstraction_settings_dict(a.abstraction().settings());
          },
          "The settings as keywords: rmdp.Abstraction(task, **abstraction.settings) builds the "
          "same abstraction.")
      .def_property_readonly("num_states",
                             [](const Abstraction& a) { return a.abstraction().num_states(); })
      .def_property_readonly("num_actions",
                             [](const Abstraction& a) { return a.abstraction().num_actions(); })
      .def_property_readonly(
          "num_abstract_states",
          [](const Abstraction& a) { return a.abstraction().num_abstract_states(); }, "|S_ab|")
      .def_property_readonly(
          "num_abstract_actions",
          [](const Abstraction& a) { return a.abstraction().num_abstract_actions(); }, "|A_ab|")
      .def_property_readonly(
          "linked", [](const Abstraction& a) { return a.abstraction().linked(); },
          "True with action_variables='linked': alpha depends on (s, a).")
      .def(
          "sigma",
          [](const Abstraction& a, std::int64_t s) {
            const auto& abs = a.abstraction();
            return abs.sigma_of(checked_state(abs, s));
          },
          py::arg("s"), "sigma with s in S_sigma.")
      .def_property_readonly(
          "state_map",
          [](const AbstractionHandle& a) {
            return readonly_view(a->abstraction().state_map(), py::cast(a));
          },
          "sigma(s) for every s (uint32, read-only, no copy).")
      .def(
          "alpha",
          [](const Abstraction& a, std::int64_t action) {
            const auto& abs = a.abstraction();
            require_fresh(abs, "alpha(a)");
            return abs.alpha_of(checked_action(abs, action));
          },
          py::arg("a"), "Fresh mode: alpha with a in A_alpha.")
      .def(
          "alpha",
          [](const Abstraction& a, std::int64_t state, std::int64_t action) {
            const auto& abs = a.abstraction();
            const StateId s = checked_state(abs, state);
            const ActionId ground = checked_action(abs, action);
            if (abs.linked() && abs.model().pair_index(s, ground) == abs.model().num_pairs())
              raise_invalid_action("alpha(s, a): action " + std::to_string(ground) + " '" +
                                   abs.model().action_name(ground) + "' is not allowed in state " +
                                   std::to_string(s) +
                                   " (linked abstract actions exist only for the pairs of A^s)");
            return abs.alpha_of(s, ground);
          },
          py::arg("s"), py::arg("a"),
          "alpha of the ground action a taken in s (both modes; linked mode: a in A^s).")
      .def_property_readonly(
          "action_map",
          [](const AbstractionHandle& a) {
            require_fresh(a->abstraction(), "action_map");
            return readonly_view(a->abstraction().action_map(), py::cast(a));
          },
          "Fresh mode: alpha(a) for every a (uint32, read-only).")
      .def_property_readonly(
          "pair_map",
          [](const AbstractionHandle& a) {
            return readonly_view(a->abstraction().pair_map(), py::cast(a));
          },
          "alpha per (s, a) pair of the model, in the order of task.transitions (uint32).")
      .def(
          "state_name",
          [](const Abstraction& a, std::int64_t sigma) {
            const auto& abs = a.abstraction();
            return abs.state_name(checked_sigma(abs, sigma));
          },
          py::arg("sigma"), "sigma printed: 'inRoom(X) ∧ seeDoor(Y)'.")
      .def(
          "action_name",
          [](const Abstraction& a, std::int64_t alpha) {
            const auto& abs = a.abstraction();
            return abs.action_name(checked_alpha(abs, alpha));
          },
          py::arg("alpha"), "alpha printed: 'goToDoorAppGoal(X)'.")
      .def_property_readonly("state_names",
                             [](const Abstraction& a) {
                               const auto& abs = a.abstraction();
                               std::vector<std::string> names;
                               for (AbstractStateId s = 0; s < abs.num_abstract_states(); ++s)
                                 names.push_back(abs.state_name(s));
                               return names;
                             })
      .def_property_readonly("action_names",
                             [](const Abstraction& a) {
                               const auto& abs = a.abstraction();
                               std::vector<std::string> names;
                               for (AbstractActionId x = 0; x < abs.num_abstract_actions(); ++x)
                                 names.push_back(abs.action_name(x));
                               return names;
                             })
      .def(
          "find_state",
          [](const Abstraction& a, const std::string& name) {
            return a.abstraction().find_state(name);
          },
          py::arg("name"), "The sigma printed exactly as name, or None.")
      .def(
          "find_action",
          [](const Abstraction& a, const std::string& name) {
            return a.abstraction().find_action(name);
          },
          py::arg("name"), "The alpha printed exactly as name, or None.")
      .def(
          "members",
          [](const AbstractionHandle& a, std::int64_t sigma) {
            const auto& abs = a->abstraction();
            return readonly_view(abs.members(checked_sigma(abs, sigma)), py::cast(a));
          },
          py::arg("sigma"), "S_sigma, increasing (uint32, read-only).")
      .def(
          "ground_actions",
          [](const AbstractionHandle& a, std::int64_t alpha) {
            const auto& abs = a->abstraction();
            return readonly_view(abs.ground_actions(checked_alpha(abs, alpha)), py::cast(a));
          },
          py::arg("alpha"), "A_alpha, increasing (uint32, read-only).")
      .def(
          "abstract_actions",
          [](const AbstractionHandle& a, std::int64_t sigma) {
            const auto& abs = a->abstraction();
            return readonly_view(abs.abstract_actions(checked_sigma(abs, sigma)), py::cast(a));
          },
          py::arg("sigma"),
          "The abstract actions sigma explores (Section 5.1), increasing (uint32, read-only).")
      .def(
          "instantiable_actions",
          [](const AbstractionHandle& a, std::int64_t s) {
            const auto& abs = a->abstraction();
            return readonly_view(abs.instantiable_actions(checked_state(abs, s)), py::cast(a));
          },
          py::arg("s"), "{alpha : A_alpha ∩ A^s non-empty}, increasing (uint32, read-only).")
      .def(
          "allowed_ground_actions",
          [](const AbstractionHandle& a, std::int64_t s, std::int64_t alpha) {
            const auto& abs = a->abstraction();
            const StateId state = checked_state(abs, s);
            return readonly_view(abs.allowed_ground_actions(state, checked_alpha(abs, alpha)),
                                 py::cast(a));
          },
          py::arg("s"), py::arg("alpha"),
          "A_alpha ∩ A^s, increasing (uint32, read-only); empty when alpha cannot be "
          "instantiated in s.")
      .def(
          "description",
          [](const Abstraction& a, std::int64_t s) {
            const auto& abs = a.abstraction();
            std::vector<std::string> atoms;
            for (const AtomId atom : abs.description(checked_state(abs, s)))
              atoms.push_back(abs.model().state_atoms().to_string(atom));
            return atoms;
          },
          py::arg("s"), "The atoms of s that are abstracted (its described predicates), as text.")
      .def(
          "grounding",
          [](const Abstraction& a, std::int64_t alpha, std::int64_t s, std::uint64_t seed) {
            const auto& abs = a.abstraction();
            const AbstractActionId x = checked_alpha(abs, alpha);
            const StateId state = checked_state(abs, s);
            Rng rng(seed);
            const abstraction::Grounding g = abs.grounding(x, state, rng);
            return py::make_tuple(g.action, grounding_name(g.kind));
          },
          py::arg("alpha"), py::arg("s"), py::arg("seed"),
          "grounding(alpha, s) of Sections 3.2 and 5.1 with a generator seeded by seed: "
          "(a, 'instantiated') with a uniform in A_alpha ∩ A^s, or (a, 'fallback') with a uniform "
          "in A^s when that is empty.")
      .def_property_readonly(
          "statistics",
          [](const Abstraction& a) {
            const auto& st = a.abstraction().statistics();
            py::dict d;
            d["seconds"] = st.seconds;
            d["distinct_patterns"] = st.distinct_patterns;
            d["max_search_leaves"] = st.max_search_leaves;
            d["link_searches"] = st.link_searches;
            return d;
          },
          "What building the abstraction did: seconds, distinct_patterns, max_search_leaves, "
          "link_searches.")
      .def_property_readonly(
          "mean_abstract_actions",
          [](const Abstraction& a) { return a.abstraction().mean_abstract_actions(); },
          "The mean of len(abstract_actions(sigma)) over S_ab.")
      .def("verify", &verify, py::kw_only(), py::arg("method") = "automatic",
           py::arg("max_enumerated_substitutions") = verify_defaults.max_enumerated_substitutions,
           py::arg("max_quotients") = verify_defaults.max_quotients,
           "Partition verification: S_sigma computed from the semantics of Section 3 and checked "
           "against the map; method 'automatic' | 'enumerate' | 'structural'. Returns an "
           "rmdp.PartitionReport. Releases the GIL.")
      .def("__repr__", [](const Abstraction& a) {
        const auto& abs = a.abstraction();
        return "rmdp.Abstraction(states=" + std::to_string(abs.num_states()) +
               ", abstract_states=" + std::to_string(abs.num_abstract_states()) +
               ", actions=" + std::to_string(abs.num_actions()) +
               ", abstract_actions=" + std::to_string(abs.num_abstract_actions()) + ")";
      });
}

}  // namespace rmdp::python
