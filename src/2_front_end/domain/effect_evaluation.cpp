#include "effect_evaluation.hpp"

#include <algorithm>

#include "rmdp/1_model/model/model_error.hpp"

namespace rmdp::domain {
namespace {

// Branch probabilities that sum to 1 in decimal may leave a rest of a few ulps in binary: such a
// rest is no "nothing happens" outcome (the checker allows sums up to 1 + 1e-9 alike).
constexpr double negligible_rest = 1e-9;

bool tuple_less(const std::vector<ConstantId>& a, const std::vector<ConstantId>& b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}

}  // namespace

// ---- compilation -------------------------------------------------------------------------------

EffectEvaluator::EffectEvaluator(const Domain& domain,
                                 const std::vector<std::vector<std::string>>& effect_variables,
                                 const model::HerbrandBase& states,
                                 const model::HerbrandBase& actions)
    : d_(domain), states_(states), action_base_(actions) {
  std::size_t whens = 0;
  for (std::size_t k = 0; k < d_.actions.size(); ++k) {
    const ActionSchema& a = d_.actions[k];
    Action compiled;
    const bool nested = std::any_of(a.outcomes.begin(), a.outcomes.end(),
                                    [](const OutcomeSchema& o) { return !o.effects.empty(); });
    if (nested) {
      std::vector<std::string> names = a.parameters;
      names.insert(names.end(), effect_variables[k].begin(), effect_variables[k].end());
      compiled.slots = compiled.bound = names.size();
      for (const OutcomeSchema& o : a.outcomes) {
        Outcome out{o.probability, {}, {}, {}};
        for (const AtomTemplate& t : o.add) out.add.push_back(compile_atom(t, names));
        for (const AtomTemplate& t : o.del) out.del.push_back(compile_atom(t, names));
        out.block = compile_block(o.effects, names, compiled.slots);
        compiled.outcomes.push_back(std::move(out));
      }
    }
    actions_.push_back(std::move(compiled));
  }
  // Number the when nodes as when_effects() does: action by action, depth first, in order.
  const auto number = [&](auto& self, std::vector<Node>& block, std::size_t bound) -> void {
    for (Node& n : block) {
      if (n.kind == EffectSchema::Kind::when) {
        n.when = whens++;
        forall_depth_.push_back(n.key_size - bound);
      }
      self(self, n.block, bound);
      for (Branch& b : n.branches) self(self, b.block, bound);
    }
  };
  for (Action& a : actions_)
    for (Outcome& o : a.outcomes) number(number, o.block, a.bound);
  conditions_.resize(whens);
  condition_count_.assign(whens, 0);
}

std::vector<EffectEvaluator::Node> EffectEvaluator::compile_block(
    const std::vector<EffectSchema>& block, std::vector<std::string>& names, std::size_t& slots) {
  std::vector<Node> out;
  for (const EffectSchema& e : block) {
    Node n;
    n.kind = e.kind;
    n.reward = e.reward;
    n.location = e.location;
    for (const AtomTemplate& t : e.atoms) n.atoms.push_back(compile_atom(t, names));
    n.key_size = names.size();
    n.first_slot = names.size();
    for (const EffectVariable& v : e.variables) {
      const auto members = d_.vocabulary->constants_of(v.type);
      n.domains.emplace_back(members.begin(), members.end());
      names.push_back(v.name);
    }
    slots = std::max(slots, names.size());
    n.block = compile_block(e.effects, names, slots);
    for (const EffectBranch& b : e.branches)
      n.branches.push_back({b.probability, compile_block(b.effects, names, slots)});
    names.resize(n.first_slot);
    out.push_back(std::move(n));
  }
  return out;
}

// A variable is the innermost of its name: a forall variable, else a parameter or effect variable
// (the checker keeps forall variables apart from those).
EffectEvaluator::Atom EffectEvaluator::compile_atom(const AtomTemplate& t,
                                                    const std::vector<std::string>& names) const {
  Atom atom{t.predicate, {}, t.location};
  for (const TemplateTerm& term : t.arguments) {
    if (!term.is_variable) {
      atom.arguments.push_back({false, term.constant});
      continue;
    }
    const auto it = std::find(names.rbegin(), names.rend(), term.variable);
    if (it == names.rend())
      throw DomainError(t.location, "variable " + term.variable + " is not bound");  // unreachable
    atom.arguments.push_back({true, static_cast<std::size_t>(names.rend() - it - 1)});
  }
  return atom;
}

// ---- the state's conditions --------------------------------------------------------------------

void EffectEvaluator::clear_conditions() {
  std::fill(condition_count_.begin(), condition_count_.end(), 0);
}

std::vector<ConstantId>& EffectEvaluator::record_condition(std::size_t w) {
  std::vector<std::vector<ConstantId>>& rows = conditions_[w];
  if (condition_count_[w] == rows.size()) rows.emplace_back();
  std::vector<ConstantId>& row = rows[condition_count_[w]++];
  row.clear();
  return row;
}

void EffectEvaluator::sort_conditions() {
  for (std::size_t w = 0; w < conditions_.size(); ++w)
    std::sort(conditions_[w].begin(),
              conditions_[w].begin() + static_cast<std::ptrdiff_t>(condition_count_[w]),
              tuple_less);
}

bool EffectEvaluator::holds(const Node& node) const {
  const auto& rows = conditions_[node.when];
  const auto end = rows.begin() + static_cast<std::ptrdiff_t>(condition_count_[node.when]);
  const auto key_end = slots_.begin() + static_cast<std::ptrdiff_t>(node.key_size);
  const auto it = std::partition_point(rows.begin(), end, [&](const std::vector<ConstantId>& row) {
    return std::lexicographical_compare(row.begin(), row.end(), slots_.begin(), key_end);
  });
  return it != end && std::equal(it->begin(), it->end(), slots_.begin(), key_end);
}

// ---- evaluation --------------------------------------------------------------------------------

void EffectEvaluator::outcomes(std::size_t k, const std::vector<ConstantId>& bound, AtomId action,
                               std::vector<EffectOutcome>& out) {
  const Action& a = actions_[k];
  action_ = action;
  slots_.assign(bound.begin(), bound.end());
  slots_.resize(std::max(a.slots, bound.size()));
  Distribution d;
  for (const Outcome& o : a.outcomes) {
    if (o.probability == 0.0) continue;
    d.assign(1, EffectOutcome{o.probability, {}, {}, 0.0});
    for (const Atom& t : o.add) d[0].add.push_back(instantiate(t));
    for (const Atom& t : o.del) d[0].del.push_back(instantiate(t));
    apply_block(o.block, d);
    for (EffectOutcome& e : d)
      if (e.probability != 0.0) out.push_back(std::move(e));
  }
}

void EffectEvaluator::apply_block(const std::vector<Node>& block, Distribution& d) {
  for (const Node& n : block) apply(n, d);
}

// Independent statements multiply; a deterministic one (add, del, reward, and a when or forall
// of such) just extends every outcome, so only `probabilistic` makes new ones.
void EffectEvaluator::apply(const Node& node, Distribution& d) {
  using Kind = EffectSchema::Kind;
  switch (node.kind) {
    case Kind::add:
    case Kind::del:
      for (const Atom& t : node.atoms) {
        const AtomId id = instantiate(t);
        for (EffectOutcome& e : d) (node.kind == Kind::add ? e.add : e.del).push_back(id);
      }
      break;
    case Kind::reward:
      for (EffectOutcome& e : d) e.reward += node.reward;
      break;
    case Kind::when:
      if (holds(node)) apply_block(node.block, d);
      break;
    case Kind::forall:
      apply_forall(node, 0, d);
      break;
    case Kind::probabilistic:
      apply_probabilistic(node, d);
      break;
  }
}

void EffectEvaluator::apply_forall(const Node& node, std::size_t i, Distribution& d) {
  if (i == node.domains.size()) {
    apply_block(node.block, d);
    return;
  }
  for (const ConstantId c : node.domains[i]) {
    slots_[node.first_slot + i] = c;
    apply_forall(node, i + 1, d);
  }
}

void EffectEvaluator::apply_probabilistic(const Node& node, Distribution& d) {
  Distribution mixture;
  double rest = 1.0;
  for (const Branch& b : node.branches) {
    rest -= b.probability;
    if (b.probability == 0.0) continue;
    Distribution branch(1, EffectOutcome{b.probability, {}, {}, 0.0});
    apply_block(b.block, branch);
    for (EffectOutcome& e : branch) mixture.push_back(std::move(e));
  }
  if (rest > negligible_rest) mixture.push_back({rest, {}, {}, 0.0});
  check_size(d.size() * mixture.size(), node.location);
  Distribution product;
  product.reserve(d.size() * mixture.size());
  for (const EffectOutcome& x : d)
    for (const EffectOutcome& y : mixture) {
      EffectOutcome z{x.probability * y.probability, x.add, x.del, x.reward + y.reward};
      z.add.insert(z.add.end(), y.add.begin(), y.add.end());
      z.del.insert(z.del.end(), y.del.begin(), y.del.end());
      product.push_back(std::move(z));
    }
  d = std::move(product);
}

void EffectEvaluator::check_size(std::size_t outcomes, const SourceLocation& at) const {
  if (outcomes > max_effect_outcomes)
    throw DomainError(at, "the effects of " + action_name() + " have more than " +
                              std::to_string(max_effect_outcomes) +
                              " outcomes in one state (independent probabilistic effects "
                              "multiply their branches)");
}

AtomId EffectEvaluator::instantiate(const Atom& atom) const {
  std::vector<ConstantId> args;
  args.reserve(atom.arguments.size());
  for (const Argument& a : atom.arguments)
    args.push_back(a.is_slot ? slots_[a.value] : static_cast<ConstantId>(a.value));
  try {
    return states_.id({atom.predicate, args});
  } catch (const model::VocabularyError& e) {
    throw DomainError(atom.location,
                      "effect atom of " + action_name() + " is ill-typed: " + e.what());
  }
}

std::string EffectEvaluator::action_name() const {
  return action_base_.to_string(action_);
}

}  // namespace rmdp::domain
