#include "rmdp/3_abstraction/abstraction/settings.hpp"

#include <stdexcept>

namespace rmdp::abstraction {

Semantics parse_semantics(std::string_view text) {
  if (text == "variant") return Semantics::variant;
  if (text == "core") return Semantics::core;
  throw AbstractionError("unknown semantics '" + std::string(text) +
                         "' (expected 'variant' or 'core')");
}

Substitution parse_substitution(std::string_view text) {
  if (text == "plain") return Substitution::plain;
  if (text == "injective") return Substitution::injective;
  throw AbstractionError("unknown substitution '" + std::string(text) +
                         "' (expected 'plain' or 'injective')");
}

ActionVariables parse_action_variables(std::string_view text) {
  if (text == "fresh") return ActionVariables::fresh;
  if (text == "linked") return ActionVariables::linked;
  throw AbstractionError("unknown action variables '" + std::string(text) +
                         "' (expected 'fresh' or 'linked')");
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
        throw AbstractionError("unknown type '" + name +
                               "' among the abstracted types (the types are: " +
                               (known.empty() ? std::string("none") : known) + ")");
      }
      listed[*t] = true;
    }
    for (TypeId t = 0; t < nt; ++t)
      for (std::optional<TypeId> a = t; a; a = v.type(*a).supertype)
        if (listed[*a]) {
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
      throw AbstractionError("unknown predicate '" + name + "' among the left-out predicates");
    if (v.predicate(*p).kind != model::PredicateKind::state)
      throw AbstractionError(
          "'" + name +
          "' is an action predicate; only state predicates can be left out of the description");
    view.described[*p] = false;
  }
  view.explore_context.assign(np, false);
  for (const std::string& name : settings.explore_by) {
    const auto p = v.find_predicate(name);
    if (!p)
      throw AbstractionError("unknown predicate '" + name + "' among the explore-by predicates");
    if (!view.described[*p])
      throw AbstractionError(
          "'" + name +
          "' among the explore-by predicates is not part of the description (an action "
          "predicate, unobserved or left out)");
    view.explore_context[*p] = true;
  }
  return view;
}

}  // namespace rmdp::abstraction
