// The checker's part for nested effects (`when`, `forall`, `probabilistic`, `reward` inside an
// outcome): atoms checked as the outcome's own, forall variables typed and named apart from the
// parameters and effect variables, branch probabilities in [0, 1] summing to at most 1.

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "checker.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::domain {
namespace ast = dsl::ast;
namespace {

// The variables of the atoms of a block that are not in `bound` (forall variables in scope).
void free_variables(const std::vector<EffectSchema>& effects, std::vector<std::string>& bound,
                    std::set<std::string>& out) {
  for (const EffectSchema& e : effects) {
    for (const AtomTemplate& t : e.atoms)
      for (const TemplateTerm& term : t.arguments)
        if (term.is_variable && std::find(bound.begin(), bound.end(), term.variable) == bound.end())
          out.insert(term.variable);
    const std::size_t outer = bound.size();
    for (const EffectVariable& v : e.variables) bound.push_back(v.name);
    free_variables(e.effects, bound, out);
    for (const EffectBranch& b : e.branches) free_variables(b.effects, bound, out);
    bound.resize(outer);
  }
}

// The first forall variable of a block whose name is in `names`.
const EffectVariable* forall_named(const std::vector<EffectSchema>& effects,
                                   const std::set<std::string>& names) {
  for (const EffectSchema& e : effects) {
    for (const EffectVariable& v : e.variables)
      if (names.contains(v.name)) return &v;
    if (const EffectVariable* v = forall_named(e.effects, names)) return v;
    for (const EffectBranch& b : e.branches)
      if (const EffectVariable* v = forall_named(b.effects, names)) return v;
  }
  return nullptr;
}

}  // namespace

// ---- nested effects ------------------------------------------------------------------------

std::vector<EffectSchema> Checker::define_effects(const std::vector<ast::Effect>& effects,
                                                  std::map<std::string, TypeId>& scope,
                                                  std::vector<std::string>& names,
                                                  std::size_t parameters, const std::string& action,
                                                  std::size_t depth) const {
  std::vector<EffectSchema> out;
  out.reserve(effects.size());
  for (const ast::Effect& e : effects)
    out.push_back(define_effect(e, scope, names, parameters, action, depth));
  return out;
}

EffectSchema Checker::define_effect(const ast::Effect& effect, std::map<std::string, TypeId>& scope,
                                    std::vector<std::string>& names, std::size_t parameters,
                                    const std::string& action, std::size_t depth) const {
  using Kind = EffectSchema::Kind;
  EffectSchema out;
  if (const auto* add = std::get_if<ast::AddEffect>(&effect.node)) {
    out.kind = Kind::add;
    out.location = add->location;
    for (const ast::Atom& atom : add->atoms)
      out.atoms.push_back(make_template(atom, scope, "effects may add"));
  } else if (const auto* del = std::get_if<ast::DelEffect>(&effect.node)) {
    out.kind = Kind::del;
    out.location = del->location;
    for (const ast::Atom& atom : del->atoms)
      out.atoms.push_back(make_template(atom, scope, "effects may delete"));
  } else if (const auto* reward = std::get_if<ast::RewardEffect>(&effect.node)) {
    out.kind = Kind::reward;
    out.location = reward->location;
    if (!std::isfinite(reward->value.value))
      fail(reward->value.location, "reward " + reward->value.spelling + " is not a finite number");
    out.reward = reward->value.value;
  } else if (const auto* when = std::get_if<ast::WhenEffect>(&effect.node)) {
    // The parser bounds the nesting of the text it reads; a tree built otherwise (a lowering from
    // another language) is bounded here, for the recursive compilation of the tree.
    if (depth >= dsl::max_effect_nesting)
      fail(when->location, "effects nested deeper than " + std::to_string(dsl::max_effect_nesting));
    out.kind = Kind::when;
    out.location = when->location;
    out.condition = when->condition;
    out.effects = define_effects(when->effects, scope, names, parameters, action, depth + 1);
  } else if (const auto* forall = std::get_if<ast::ForallEffect>(&effect.node)) {
    out = define_forall(*forall, scope, names, parameters, action, depth);
  } else {
    out = define_probabilistic(std::get<ast::ProbabilisticEffect>(effect.node), scope, names,
                               parameters, action, depth);
  }
  return out;
}

EffectSchema Checker::define_forall(const ast::ForallEffect& forall,
                                    std::map<std::string, TypeId>& scope,
                                    std::vector<std::string>& names, std::size_t parameters,
                                    const std::string& action, std::size_t depth) const {
  if (depth >= dsl::max_effect_nesting)
    fail(forall.location, "effects nested deeper than " + std::to_string(dsl::max_effect_nesting));
  EffectSchema out;
  out.kind = EffectSchema::Kind::forall;
  out.location = forall.location;
  const std::size_t outer = names.size();
  for (const ast::ActionParam& v : forall.variables) {
    const std::string& name = v.variable.name;
    const auto known = std::find(names.begin(), names.end(), name);
    if (known != names.end())
      fail(v.variable.location,
           "forall variable " + name + " is already " +
               (known - names.begin() < static_cast<std::ptrdiff_t>(parameters)
                    ? "a parameter of action '" + action + "'"
                    : std::string("a variable of this or an enclosing forall")) +
               ": give it another name");
    const TypeId type = type_of(v.type);
    names.push_back(name);
    scope[name] = type;
    out.variables.push_back({name, type, v.location});
  }
  out.effects = define_effects(forall.effects, scope, names, parameters, action, depth + 1);
  for (std::size_t i = outer; i < names.size(); ++i) scope.erase(names[i]);
  names.resize(outer);
  return out;
}

EffectSchema Checker::define_probabilistic(const ast::ProbabilisticEffect& p,
                                           std::map<std::string, TypeId>& scope,
                                           std::vector<std::string>& names, std::size_t parameters,
                                           const std::string& action, std::size_t depth) const {
  if (depth >= dsl::max_effect_nesting)
    fail(p.location, "effects nested deeper than " + std::to_string(dsl::max_effect_nesting));
  EffectSchema out;
  out.kind = EffectSchema::Kind::probabilistic;
  out.location = p.location;
  double total = 0.0;
  for (const ast::ProbabilisticBranch& b : p.branches) {
    if (!(b.probability.value >= 0.0 && b.probability.value <= 1.0))
      fail(b.probability.location,
           "branch probability " + b.probability.spelling + " is not in [0, 1]");
    total += b.probability.value;
    out.branches.push_back({b.probability.value,
                            define_effects(b.effects, scope, names, parameters, action, depth + 1),
                            b.location});
  }
  if (total > 1.0 + 1e-9)
    fail(p.location, "branch probabilities of a probabilistic effect of action '" + action +
                         "' sum to " + number(total) + ", more than 1");
  return out;
}

// The effect variables of an action (those of its effect atoms that are neither parameters nor
// forall variables) are bound by its precondition, and visible in every `when` condition: a
// forall variable of the same name would be two variables in one.
void Checker::check_forall_names(const ActionSchema& a, const std::string& action) {
  std::set<std::string> effect_variables;
  for (const OutcomeSchema& o : a.outcomes) {
    std::vector<std::string> bound = a.parameters;
    for (const auto* atoms : {&o.add, &o.del})
      for (const AtomTemplate& t : *atoms)
        for (const TemplateTerm& term : t.arguments)
          if (term.is_variable &&
              std::find(bound.begin(), bound.end(), term.variable) == bound.end())
            effect_variables.insert(term.variable);
    free_variables(o.effects, bound, effect_variables);
  }
  for (const OutcomeSchema& o : a.outcomes)
    if (const EffectVariable* v = forall_named(o.effects, effect_variables))
      fail(v->location, "forall variable " + v->name + " of action '" + action +
                            "' is also an effect variable (one its precondition binds, used "
                            "outside the forall): give it another name");
}

}  // namespace rmdp::domain
