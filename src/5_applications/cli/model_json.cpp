#include "model_json.hpp"

#include <cstddef>
#include <ostream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::cli {
namespace {

using Json = nlohmann::ordered_json;  // keys in the documented order

/// Writes `"key": [` then one element per line (element(i) for i < n), then `]`, at `indent`.
template <class Element>
void write_array(std::ostream& out, std::string_view indent, std::string_view key, std::size_t n,
                 Element&& element) {
  out << indent << Json(key).dump() << ": [";
  for (std::size_t i = 0; i < n; ++i) {
    out << (i == 0 ? "\n" : ",\n") << indent << "  " << element(i).dump();
  }
  if (n > 0) out << '\n' << indent;
  out << ']';
}

// Types, constants and predicates, with the observed mask of the state predicates.
void write_vocabulary(std::ostream& out, const model::Vocabulary& vocabulary,
                      const std::vector<bool>& observed) {
  out << "  \"vocabulary\": {\n";
  write_array(out, "    ", "types", vocabulary.num_types(), [&](std::size_t i) {
    const model::Type& type = vocabulary.type(static_cast<TypeId>(i));
    Json j;
    j["name"] = type.name;
    // One supertype or none: "supertype" as format version 2 always had it. Several: the list
    // instead, so that a reader expecting one supertype fails rather than misreads the type.
    if (type.supertypes.size() <= 1) {
      j["supertype"] = type.supertypes.empty()
                           ? Json(nullptr)
                           : Json(vocabulary.type(type.supertypes.front()).name);
    } else {
      Json names = Json::array();
      for (TypeId s : type.supertypes) names.push_back(vocabulary.type(s).name);
      j["supertypes"] = std::move(names);
    }
    return j;
  });
  out << ",\n";
  write_array(out, "    ", "constants", vocabulary.num_constants(), [&](std::size_t i) {
    const model::Constant& constant = vocabulary.constant(static_cast<ConstantId>(i));
    Json j;
    j["name"] = constant.name;
    j["type"] = vocabulary.type(constant.type).name;
    return j;
  });
  out << ",\n";
  write_array(out, "    ", "predicates", vocabulary.num_predicates(), [&](std::size_t i) {
    const model::Predicate& predicate = vocabulary.predicate(static_cast<PredicateId>(i));
    const bool is_state = predicate.kind == model::PredicateKind::state;
    Json arguments = Json::array();
    for (const TypeId t : predicate.argument_types) arguments.push_back(vocabulary.type(t).name);
    Json j;
    j["name"] = predicate.name;
    j["kind"] = is_state ? "state" : "action";
    j["arguments"] = std::move(arguments);
    j["observed"] = is_state && i < observed.size() && observed[i];
    return j;
  });
  out << "\n  },\n";
}

// Every state with its atoms, reward and goal flag (and `"terminal": true` for a terminal state
// that is not a goal: models without them are written as before); every ground action.
void write_states_and_actions(std::ostream& out, const model::TabularRmdp& model) {
  const model::HerbrandBase& state_atoms = model.state_atoms();
  write_array(out, "  ", "states", model.num_states(), [&](std::size_t i) {
    const auto s = static_cast<StateId>(i);
    Json atoms = Json::array();
    for (const AtomId atom : model.state_description(s).atoms())
      atoms.push_back(state_atoms.to_string(atom));
    Json j;
    j["id"] = s;
    j["atoms"] = std::move(atoms);
    j["reward"] = model.state_reward(s);
    j["goal"] = model.is_goal(s);
    if (model.is_terminal(s) && !model.is_goal(s)) j["terminal"] = true;
    return j;
  });
  out << ",\n";

  write_array(out, "  ", "actions", model.num_actions(), [&](std::size_t i) {
    const auto a = static_cast<ActionId>(i);
    Json j;
    j["id"] = a;
    j["atom"] = model.action_name(a);
    return j;
  });
  out << ",\n";
}

// b0 as its support.
void write_initial(std::ostream& out, const model::TabularRmdp& model) {
  const auto initial = model.initial_distribution();
  std::size_t support = 0;
  for (const double p : initial) support += p != 0.0 ? 1 : 0;
  std::size_t next_initial = 0;  // write_array asks for elements in order
  write_array(out, "  ", "initial", support, [&](std::size_t) {
    while (initial[next_initial] == 0.0) ++next_initial;
    Json j;
    j["state"] = next_initial;
    j["probability"] = initial[next_initial];
    ++next_initial;
    return j;
  });
  out << ",\n";
}

void write_transitions(std::ostream& out, const model::TabularRmdp& model) {
  // One row per (s, a) pair, in pair order: by state, then by increasing action id.
  std::vector<StateId> pair_state(model.num_pairs());
  for (StateId s = 0; s < model.num_states(); ++s) {
    const std::size_t begin = model.pair_begin(s);
    for (std::size_t k = 0; k < model.allowed_actions(s).size(); ++k) pair_state[begin + k] = s;
  }
  write_array(out, "  ", "transitions", model.num_pairs(), [&](std::size_t p) {
    const StateId s = pair_state[p];
    Json outcomes = Json::array();
    for (const model::Outcome& o : model.outcomes(p)) {
      Json outcome;
      outcome["next"] = o.state;
      outcome["probability"] = o.probability;
      outcome["reward"] = o.reward;
      outcomes.push_back(std::move(outcome));
    }
    Json j;
    j["state"] = s;
    j["action"] = model.allowed_actions(s)[p - model.pair_begin(s)];
    j["outcomes"] = std::move(outcomes);
    return j;
  });
}

}  // namespace

void write_model_json(std::ostream& out, const model::Task& task) {
  const model::TabularRmdp& model = task.model;
  const model::Vocabulary& vocabulary = model.vocabulary();

  Json parameters = Json::object();
  for (const auto& [name, value] : task.parameters) parameters[name] = value;

  out << "{\n";
  out << "  \"format\": " << Json(model_json_format).dump() << ",\n";
  out << "  \"format_version\": " << model_json_version << ",\n";
  out << "  \"domain\": " << Json(task.domain_name).dump() << ",\n";
  out << "  \"parameters\": " << parameters.dump() << ",\n";
  out << "  \"discount\": " << Json(model.discount()).dump() << ",\n";
  out << "  \"horizon\": " << Json(model.horizon()).dump() << ",\n";

  write_vocabulary(out, vocabulary, task.observed);
  write_states_and_actions(out, model);
  write_initial(out, model);
  write_transitions(out, model);
  out << "\n}\n";
}

}  // namespace rmdp::cli
