#include "part_keys.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/4_learning/agents/policy_selector.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

namespace rmdp::experiment::detail {
namespace {

enum class Kind {
  real,            ///< a number (integer or float)
  count,           ///< an integer >= 0
  positive_count,  ///< an integer >= 1
  choice,          ///< one of a few names
  names,           ///< a list of strings
  boolean,         ///< true or false
  exclusions,      ///< a list of "PREDICATE:ACTION" strings (AbstractionSettings::explore_except)
};

/// Checks one real value by setting it alone on the default parameters and validating them as
/// the learners do; returns the learners' complaint, or empty.
std::string real_problem(std::string_view key, double value) {
  agents::S2lParameters p;
  try {
    if (key == "initial_temperature" || key == "temperature_step") {
      const agents::PolicySelector probe(2, key == "initial_temperature" ? value : 0.0,
                                         key == "temperature_step" ? value : 0.05);
      return {};
    }
    learn::SarsaLambdaParameters& s = p.sarsa;
    if (key == "epsilon") s.epsilon = value;
    if (key == "learning_rate") s.learning_rate = value;
    if (key == "discount") s.discount = value;
    if (key == "trace_decay") s.trace_decay = value;
    if (key == "trace_cutoff") s.trace_cutoff = value;
    if (key == "initial_q") s.initial_q = value;
    learn::validate(s);
  } catch (const SettingsError& e) {
    return e.problem();
  }
  return {};
}

struct KeyInfo {
  Kind kind;
  std::vector<std::string> choices;
};

const std::map<std::string, KeyInfo, std::less<>>& key_infos() {
  static const std::map<std::string, KeyInfo, std::less<>> infos = {
      {"epsilon", {Kind::real, {}}},
      {"learning_rate", {Kind::real, {}}},
      {"discount", {Kind::real, {}}},
      {"trace_decay", {Kind::real, {}}},
      {"trace_cutoff", {Kind::real, {}}},
      {"initial_q", {Kind::real, {}}},
      {"initial_temperature", {Kind::real, {}}},
      {"temperature_step", {Kind::real, {}}},
      {"episodes", {Kind::positive_count, {}}},
      {"max_steps", {Kind::positive_count, {}}},
      {"eval_every", {Kind::count, {}}},
      {"seed_stream", {Kind::count, {}}},
      {"abstracted_types", {Kind::names, {}}},
      {"left_out_predicates", {Kind::names, {}}},
      {"explore_by", {Kind::names, {}}},
      {"explore_all", {Kind::boolean, {}}},
      {"explore_except", {Kind::exclusions, {}}},
      {"action_variables", {Kind::choice, {"fresh", "linked"}}},
      {"semantics", {Kind::choice, {"variant", "core"}}},
      {"substitution", {Kind::choice, {"plain", "injective"}}},
  };
  return infos;
}

bool known_choice(std::string_view key, const std::string& name) {
  if (key == "action_variables") return abstraction::action_variables_from_name(name).has_value();
  if (key == "semantics") return abstraction::semantics_from_name(name).has_value();
  return abstraction::substitution_from_name(name).has_value();
}

std::string choices_text(const std::vector<std::string>& choices) {
  std::string text;
  for (std::size_t i = 0; i < choices.size(); ++i)
    text += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return text;
}

nlohmann::json read_names(const toml::array& array, const Place& place, const TomlPlaces& places,
                          bool exclusions) {
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t i = 0; i < array.size(); ++i) {
    const toml::node& element = *array.get(i);
    const Place at = places.at(element, place.key);
    std::string name = string_value(element, at);
    if (exclusions && !abstraction::explore_exclusion_from_string(name))
      fail(at, "must be \"PREDICATE:ACTION\" (a state predicate and an action predicate), got \"" +
                   name + "\"");
    names.push_back(std::move(name));
  }
  return names;
}

/// One value of a parameter (not a grid), checked.
nlohmann::json read_one(std::string_view key, const KeyInfo& info, const toml::node& node,
                        const Place& place, const TomlPlaces& places) {
  switch (info.kind) {
    case Kind::real: {
      double value = 0.0;
      if (const auto* i = node.as_integer()) {
        value = static_cast<double>(i->get());
      } else if (const auto* f = node.as_floating_point()) {
        value = f->get();
      } else {
        fail(place, "must be a number, got " + type_name(node));
      }
      const std::string problem = real_problem(key, value);
      if (!problem.empty()) fail(place, problem);
      return value;
    }
    case Kind::count:
    case Kind::positive_count: {
      const std::int64_t value = integer_value(node, place);
      const std::int64_t least = info.kind == Kind::count ? 0 : 1;
      if (value < least)
        fail(place, "must be at least " + std::to_string(least) + ", got " + std::to_string(value));
      return static_cast<std::uint64_t>(value);
    }
    case Kind::choice: {
      const std::string name = string_value(node, place);
      if (!known_choice(key, name))
        fail(place, "must be " + choices_text(info.choices) + ", got \"" + name + "\"");
      return name;
    }
    case Kind::names:
    case Kind::exclusions:
      return read_names(array_value(node, place), place, places, info.kind == Kind::exclusions);
    case Kind::boolean:
      if (const auto* b = node.as_boolean()) return b->get();
      fail(place, "must be true or false, got " + type_name(node));
  }
  return nullptr;
}

/// Whether `node` is a grid of values of a parameter of this kind.
bool is_grid(const KeyInfo& info, const toml::node& node, const Place& place) {
  const toml::array* array = node.as_array();
  if (array == nullptr) return false;
  if (info.kind != Kind::names && info.kind != Kind::exclusions) return true;
  std::size_t arrays = 0;
  for (const toml::node& element : *array) arrays += element.is_array() ? 1 : 0;
  if (arrays != 0 && arrays != array->size())
    fail(place, "must be a list of strings or a grid of such lists (an array of arrays)");
  return arrays != 0;
}

}  // namespace

const std::vector<std::string>& entry_keys() {
  static const std::vector<std::string> keys = {
      "name", "algorithm",
      // the learners'
      "epsilon", "learning_rate", "discount", "trace_decay", "trace_cutoff", "initial_q",
      "initial_temperature", "temperature_step", "episodes", "max_steps", "eval_every",
      // the abstraction's
      "abstracted_types", "left_out_predicates", "explore_by", "explore_all", "explore_except",
      "action_variables", "semantics", "substitution",
      // the run's
      "save", "seed_stream", "transfer"};
  return keys;
}

const std::vector<std::string>& parameter_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& [name, info] : key_infos()) k.push_back(name);
    return k;
  }();
  return keys;
}

nlohmann::json builtin_default(std::string_view key, bool with_transfer) {
  const agents::S2lParameters p;
  const abstraction::AbstractionSettings a;
  const ExperimentSettings e;
  if (key == "initial_temperature") return agents::paper_initial_temperature(with_transfer);
  if (key == "epsilon") return p.sarsa.epsilon;
  if (key == "learning_rate") return p.sarsa.learning_rate;
  if (key == "trace_decay") return p.sarsa.trace_decay;
  if (key == "trace_cutoff") return p.sarsa.trace_cutoff;
  if (key == "initial_q") return p.sarsa.initial_q;
  if (key == "temperature_step") return p.temperature_step;
  if (key == "episodes") return e.episodes;
  if (key == "eval_every") return e.eval_every;
  if (key == "seed_stream") return 0u;
  if (key == "left_out_predicates") return a.left_out_predicates;
  if (key == "explore_by") return a.explore_by;
  if (key == "explore_all") return a.explore_all;
  if (key == "explore_except") return exclusions_json(a.explore_except);
  if (key == "action_variables") return abstraction::to_string(a.action_variables);
  if (key == "semantics") return abstraction::to_string(a.semantics);
  if (key == "substitution") return abstraction::to_string(a.substitution);
  return nullptr;  // discount, max_steps: the task's; abstracted_types: every type
}

ParameterValues read_parameter(std::string_view key, const toml::node& node,
                               const std::string& path, const TomlPlaces& places) {
  const KeyInfo& info = key_infos().find(key)->second;
  const Place place = places.at(node, path);
  ParameterValues result;
  if (!is_grid(info, node, place)) {
    result.values.push_back(read_one(key, info, node, place, places));
    result.places.push_back(place);
    return result;
  }
  const toml::array& grid = *node.as_array();
  if (grid.empty()) fail(place, "an empty array is a grid of no values");
  for (const toml::node& element : grid) {
    const Place at = places.at(element, path);
    nlohmann::json value = read_one(key, info, element, at, places);
    const auto same = std::find(result.values.begin(), result.values.end(), value);
    if (same != result.values.end())
      fail(at, "the grid repeats the value " + assignment_text(value));
    result.values.push_back(std::move(value));
    result.places.push_back(at);
  }
  return result;
}

void apply_parameter(std::string_view key, const nlohmann::json& value, RunSpec& run) {
  learn::SarsaLambdaParameters& s = run.settings.parameters.sarsa;
  abstraction::AbstractionSettings& a = run.abstraction;
  if (key == "epsilon") s.epsilon = value.get<double>();
  if (key == "learning_rate") s.learning_rate = value.get<double>();
  if (key == "discount") {
    run.discount_from_task = value.is_null();
    if (!value.is_null()) s.discount = value.get<double>();
  }
  if (key == "trace_decay") s.trace_decay = value.get<double>();
  if (key == "trace_cutoff") s.trace_cutoff = value.get<double>();
  if (key == "initial_q") s.initial_q = value.get<double>();
  if (key == "initial_temperature")
    run.settings.parameters.initial_temperature = value.get<double>();
  if (key == "temperature_step") run.settings.parameters.temperature_step = value.get<double>();
  if (key == "episodes") run.settings.episodes = value.get<std::size_t>();
  if (key == "max_steps") {
    run.settings.max_steps.reset();
    if (!value.is_null()) run.settings.max_steps = value.get<std::size_t>();
  }
  if (key == "eval_every") run.settings.eval_every = value.get<std::size_t>();
  if (key == "abstracted_types") {
    a.abstracted_types.reset();
    if (!value.is_null()) a.abstracted_types = value.get<std::vector<std::string>>();
  }
  if (key == "left_out_predicates") a.left_out_predicates = value.get<std::vector<std::string>>();
  if (key == "explore_by") a.explore_by = value.get<std::vector<std::string>>();
  if (key == "explore_all") a.explore_all = value.get<bool>();
  if (key == "explore_except") {
    a.explore_except.clear();
    for (const std::string& text : value.get<std::vector<std::string>>())
      a.explore_except.push_back(*abstraction::explore_exclusion_from_string(text));
  }
  if (key == "action_variables")
    a.action_variables = *abstraction::action_variables_from_name(value.get<std::string>());
  if (key == "semantics") a.semantics = *abstraction::semantics_from_name(value.get<std::string>());
  if (key == "substitution")
    a.substitution = *abstraction::substitution_from_name(value.get<std::string>());
}

nlohmann::json exclusions_json(const std::vector<abstraction::ExploreExclusion>& exclusions) {
  nlohmann::json texts = nlohmann::json::array();
  for (const abstraction::ExploreExclusion& e : exclusions) texts.push_back(to_string(e));
  return texts;
}

std::optional<Algorithm> algorithm_from_name(std::string_view name) {
  for (Algorithm a : {Algorithm::sarsa, Algorithm::active, Algorithm::passive, Algorithm::s2l})
    if (name == to_string(a)) return a;
  return std::nullopt;
}

std::string assignment_text(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

}  // namespace rmdp::experiment::detail
