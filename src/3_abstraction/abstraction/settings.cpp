#include "rmdp/3_abstraction/abstraction/settings.hpp"

#include <stdexcept>

namespace rmdp::abstraction {
namespace {

// The fields resolve() checks, as SettingsError names them.
constexpr const char* abstracted_types_field = "AbstractionSettings::abstracted_types";
constexpr const char* left_out_field = "AbstractionSettings::left_out_predicates";
constexpr const char* explore_by_field = "AbstractionSettings::explore_by";
constexpr const char* explore_all_field = "AbstractionSettings::explore_all";
constexpr const char* explore_except_field = "AbstractionSettings::explore_except";

// The explore_except entries as (state predicate, action predicate) ids.
std::vector<std::pair<PredicateId, PredicateId>> resolve_exclusions(
    const std::vector<ExploreExclusion>& exclusions, const model::Vocabulary& v,
    const std::vector<bool>& described) {
  std::vector<std::pair<PredicateId, PredicateId>> out;
  for (const ExploreExclusion& e : exclusions) {
    const std::string entry = " in the explore-except entry '" + to_string(e) + "'";
    const auto p = v.find_predicate(e.predicate);
    if (!p)
      throw SettingsError(explore_except_field, "unknown predicate '" + e.predicate + "'" + entry);
    if (!described[*p])
      throw SettingsError(explore_except_field,
                          "'" + e.predicate + "'" + entry +
                              " is not part of the description (an action predicate, unobserved "
                              "or left out)");
    const auto a = v.find_predicate(e.action);
    if (!a) throw SettingsError(explore_except_field, "unknown action '" + e.action + "'" + entry);
    if (v.predicate(*a).kind != model::PredicateKind::action)
      throw SettingsError(explore_except_field,
                          "'" + e.action + "'" + entry + " is a state predicate, not an action");
    out.emplace_back(*p, *a);
  }
  return out;
}

}  // namespace

std::optional<Semantics> semantics_from_name(std::string_view name) {
  if (name == "variant") return Semantics::variant;
  if (name == "core") return Semantics::core;
  return std::nullopt;
}

std::optional<Substitution> substitution_from_name(std::string_view name) {
  if (name == "plain") return Substitution::plain;
  if (name == "injective") return Substitution::injective;
  return std::nullopt;
}

std::optional<ActionVariables> action_variables_from_name(std::string_view name) {
  if (name == "fresh") return ActionVariables::fresh;
  if (name == "linked") return ActionVariables::linked;
  return std::nullopt;
}

std::string to_string(const ExploreExclusion& exclusion) {
  return exclusion.predicate + ":" + exclusion.action;
}

std::optional<ExploreExclusion> explore_exclusion_from_string(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size() ||
      text.find(':', colon + 1) != std::string_view::npos)
    return std::nullopt;
  return ExploreExclusion{std::string(text.substr(0, colon)), std::string(text.substr(colon + 1))};
}

const char* to_string(Semantics semantics) {
  return semantics == Semantics::variant ? "variant" : "core";
}
const char* to_string(Substitution substitution) {
  return substitution == Substitution::plain ? "plain" : "injective";
}
const char* to_string(ActionVariables action_variables) {
  return action_variables == ActionVariables::fresh ? "fresh" : "linked";
}

DescriptionView resolve(const AbstractionSettings& settings, const model::Vocabulary& v,
                        const std::vector<bool>& observed) {
  DescriptionView view;
  const std::size_t nt = v.num_types();
  view.abstracted_type.assign(nt, !settings.abstracted_types.has_value());
  if (settings.abstracted_types) {
    std::vector<bool> listed(nt, false);
    for (const std::string& name : *settings.abstracted_types) {
      const auto t = v.find_type(name);
      if (!t) {
        std::string known;
        for (TypeId i = 0; i < nt; ++i) known += (i ? ", " : "") + v.type(i).name;
        throw SettingsError(abstracted_types_field,
                            "unknown type '" + name +
                                "' among the abstracted types (the types are: " +
                                (known.empty() ? std::string("none") : known) + ")");
      }
      listed[*t] = true;
    }
    for (TypeId t = 0; t < nt; ++t)
      for (TypeId a : v.ancestors(t))  // a listed type covers its subtypes through any path
        if (listed[a]) {
          view.abstracted_type[t] = true;
          break;
        }
  }
  view.abstracted_constant.resize(v.num_constants());
  for (ConstantId c = 0; c < v.num_constants(); ++c)
    view.abstracted_constant[c] = view.abstracted_type[v.constant(c).type];

  const std::size_t np = v.num_predicates();
  if (!observed.empty() && observed.size() != np)
    throw std::invalid_argument("observed mask has " + std::to_string(observed.size()) +
                                " entries for " + std::to_string(np) + " predicates");
  view.described.assign(np, false);
  for (PredicateId p = 0; p < np; ++p)
    view.described[p] =
        v.predicate(p).kind == model::PredicateKind::state && (observed.empty() || observed[p]);
  for (const std::string& name : settings.left_out_predicates) {
    const auto p = v.find_predicate(name);
    if (!p)
      throw SettingsError(left_out_field,
                          "unknown predicate '" + name + "' among the left-out predicates");
    if (v.predicate(*p).kind != model::PredicateKind::state)
      throw SettingsError(
          left_out_field,
          "'" + name +
              "' is an action predicate; only state predicates can be left out of the description");
    view.described[*p] = false;
  }
  view.explore_context.assign(np, false);
  for (const std::string& name : settings.explore_by) {
    const auto p = v.find_predicate(name);
    if (!p)
      throw SettingsError(explore_by_field,
                          "unknown predicate '" + name + "' among the explore-by predicates");
    if (!view.described[*p])
      throw SettingsError(explore_by_field,
                          "'" + name +
                              "' among the explore-by predicates is not part of the description "
                              "(an action predicate, unobserved or left out)");
    view.explore_context[*p] = true;
  }
  if (settings.explore_all && !settings.explore_by.empty())
    throw SettingsError(explore_by_field,
                        "has no effect when every abstract action is explored "
                        "(AbstractionSettings::explore_all)");
  if (settings.explore_all && settings.action_variables == ActionVariables::linked)
    throw SettingsError(explore_all_field,
                        "cannot be combined with linked action variables "
                        "(AbstractionSettings::action_variables = linked): a linked abstract "
                        "action names the variables of the abstract state it was taken in");
  view.explore_exclusions = resolve_exclusions(settings.explore_except, v, view.described);
  return view;
}

}  // namespace rmdp::abstraction
