#pragma once
// Small hand-made RMDPs shared by the tests, each with values known in closed form.

#include <memory>
#include <string>
#include <vector>

#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::test {

/// Vocabulary with a type `cell` of n constants, state predicate at(cell), action predicates
/// right and stay (0-ary): enough for chain-shaped models.
struct ChainVocabulary {
  std::shared_ptr<model::Vocabulary> vocabulary = std::make_shared<model::Vocabulary>();
  std::shared_ptr<model::HerbrandBase> states;
  std::shared_ptr<model::HerbrandBase> actions;
  rmdp::PredicateId at = 0;

  explicit ChainVocabulary(std::size_t n) {
    const rmdp::TypeId cell = vocabulary->add_type("cell");
    for (std::size_t i = 0; i < n; ++i) vocabulary->add_constant("s" + std::to_string(i), cell);
    at = vocabulary->add_predicate("at", model::PredicateKind::state, {cell});
    vocabulary->add_predicate("right", model::PredicateKind::action, {});
    vocabulary->add_predicate("stay", model::PredicateKind::action, {});
    states = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::state);
    actions = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::action);
  }
  model::StateDescription state(std::size_t i) const {
    return model::StateDescription{states->id({at, {static_cast<rmdp::ConstantId>(i)}})};
  }
};

/// Chain s0 -> s1 -> ... -> s{n-1} (goal, R = 1 on entry). Action `right` (id 0) moves right with
/// probability p and stays otherwise; action `stay` (id 1) stays. b0 = s0.
/// With the policy "always right", x = p / (1 - gamma (1 - p)): V(s_i) = x^(n-1-i) gamma^(n-2-i).
inline model::TabularRmdp make_chain(std::size_t n, double p, double gamma) {
  ChainVocabulary v(n);
  model::TabularRmdpBuilder b(v.states, v.actions);
  for (std::size_t i = 0; i < n; ++i) b.add_state(v.state(i), i + 1 == n ? 1.0 : 0.0, i + 1 == n);
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("stay"), {}}));
  for (rmdp::StateId s = 0; s + 1 < n; ++s) {
    b.add_transition(s, 0, s + 1, p);
    if (p < 1.0) b.add_transition(s, 0, s, 1.0 - p);
    b.add_transition(s, 1, s, 1.0);
  }
  std::vector<double> b0(n, 0.0);
  b0[0] = 1.0;
  b.set_initial(b0);
  b.set_discount(gamma);
  b.set_horizon(1000);
  return b.build();
}

/// A cliff walk s0 -> s1 -> s2 (goal, R = 1 on entry): action `right` (id 0) moves right with
/// probability p and falls into s3 (R = -1 on entry) otherwise; `stay` (id 1) stays at a cost of
/// R(s, a, s') = -0.05. s3 is a terminal state that is not a goal, or with `disguised` a goal (the
/// workaround before terminal states existed): both have the same values. b0 = s0. With p = 0.9
/// and gamma = 0.9, "always right" is optimal: V(s1) = 2p - 1, V(s0) = p gamma V(s1) - (1 - p).
inline model::TabularRmdp make_cliff(double p, double gamma, bool disguised = false) {
  ChainVocabulary v(4);
  model::TabularRmdpBuilder b(v.states, v.actions);
  b.add_state(v.state(0));
  b.add_state(v.state(1));
  b.add_state(v.state(2), 1.0, true);
  b.add_state(v.state(3), -1.0, disguised, !disguised);
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("right"), {}}));
  b.add_action(v.actions->id({*v.vocabulary->find_predicate("stay"), {}}));
  for (rmdp::StateId s = 0; s < 2; ++s) {
    b.add_transition(s, 0, s + 1, p);
    b.add_transition(s, 0, 3, 1.0 - p);
    b.add_transition(s, 1, s, 1.0, -0.05);
  }
  b.set_initial({1.0, 0.0, 0.0, 0.0});
  b.set_discount(gamma);
  b.set_horizon(1000);
  return b.build();
}

}  // namespace rmdp::test
