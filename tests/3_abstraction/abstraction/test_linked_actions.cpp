// Linked abstract actions (ActionVariables::linked): alpha's arguments are the abstract state's
// variables where the ground action's constants occur in the description, fresh variables
// elsewhere.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "models.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;
using Catch::Matchers::Contains;

namespace {

AbstractionSettings linked(Semantics semantics = Semantics::variant) {
  AbstractionSettings s;
  s.action_variables = ActionVariables::linked;
  s.semantics = semantics;
  return s;
}

const std::vector<std::string>& linked_actions() {
  static const std::vector<std::string> a = {
      "goToDoorAppGoal(d1)",  "goToDoorAppGoal(d2)",  "goToDoorAppGoal(d3)", "goToDoorAwayGoal(d1)",
      "goToDoorAwayGoal(d2)", "goToDoorAwayGoal(d3)", "goToEmptyAppGoal"};
  return a;
}

// The example of docs/abstraction.md, "Linked abstract actions" (d1 plays d5, d3 plays d7), the
// same sigma with other doors, two symmetric doors, two doors in different roles twice, and a
// corridor with a folded door (for core semantics).
const std::vector<test::ListedState>& linked_states() {
  static const std::vector<test::ListedState> s = {
      /* 0 */ {"inRoom(r2) ∧ seeDoor(d1) ∧ appGoal(d1) ∧ nearGoal",
               {"goToDoorAppGoal(d1)", "goToDoorAppGoal(d3)", "goToEmptyAppGoal"},
               3},
      /* 1 */
      {"inRoom(r1) ∧ seeDoor(d2) ∧ appGoal(d2) ∧ nearGoal",
       {"goToDoorAppGoal(d1)", "goToDoorAppGoal(d2)"},
       0},
      /* 2 */
      {"inCorridor(c1) ∧ seeDoor(d1) ∧ seeDoor(d2)",
       {"goToDoorAwayGoal(d1)", "goToDoorAwayGoal(d2)", "goToDoorAwayGoal(d3)"},
       0},
      /* 3 */ {"inRoom(r2) ∧ nearGoal", {}, -1, true},
      /* 4 */
      {"inRoom(r1) ∧ seeDoor(d1) ∧ seeDoor(d2) ∧ appGoal(d1) ∧ awayGoal(d2)",
       {"goToDoorAppGoal(d1)", "goToDoorAwayGoal(d1)", "goToDoorAwayGoal(d2)"},
       0},
      /* 5 */
      {"inRoom(r2) ∧ seeDoor(d3) ∧ seeDoor(d1) ∧ appGoal(d3) ∧ awayGoal(d1)",
       {"goToDoorAppGoal(d3)", "goToDoorAwayGoal(d1)"},
       0},
      /* 6 */
      {"inCorridor(c1) ∧ seeDoor(d1) ∧ seeDoor(d3) ∧ appGoal(d1)",
       {"goToDoorAppGoal(d1)", "goToDoorAwayGoal(d3)"},
       0},
  };
  return s;
}

struct LinkedModel {
  test::Bases bases;
  model::TabularRmdp model;
  explicit LinkedModel(int order = 0)
      : bases(test::navigation_vocabulary(order)),
        model(test::make_listed(bases, linked_states(), linked_actions())) {}
  rmdp::ActionId action(const std::string& name) const {
    for (rmdp::ActionId a = 0; a < model.num_actions(); ++a)
      if (model.action_name(a) == name) return a;
    FAIL("no action " << name);
    return 0;
  }
};

// The linked alpha of (s, a) by name; model names print without spaces (`goToDoorAppGoal(d1)`).
std::string linked_name(const Abstraction& abs, rmdp::StateId s, const std::string& action) {
  const model::TabularRmdp& m = abs.model();
  for (const rmdp::ActionId a : m.allowed_actions(s))
    if (m.action_name(a) == action) return abs.action_name(abs.alpha_of(s, a));
  FAIL("action " << action << " is not allowed in state " << s);
  return {};
}

std::vector<std::string> names_of(const Abstraction& abs,
                                  std::span<const AbstractActionId> alphas) {
  std::vector<std::string> out;
  for (const auto a : alphas) out.push_back(abs.action_name(a));
  return out;
}

// The definition, by brute force and independently of the canonical labelling and of the
// homomorphism search: over every injective, exact-type substitution theta of sigma's variables by
// the description's constants with sigma·theta ⊆ description(s), the action atom with each constant
// theta(v) replaced by v and every other abstracted constant by a fresh variable (k, k+1, ... by
// first appearance); the lexicographically smallest argument list (variables by index).
AbstractAction oracle(const Abstraction& abs, rmdp::StateId s, rmdp::ActionId a) {
  const model::TabularRmdp& m = abs.model();
  const model::Vocabulary& v = abs.vocabulary();
  const AbstractState& sigma = abs.state(abs.sigma_of(s));
  std::set<model::Atom> description;
  std::vector<rmdp::ConstantId> constants;
  for (const rmdp::AtomId id : abs.description(s)) {
    const model::Atom atom = m.state_atoms().atom(id);
    description.insert(atom);
    for (const auto c : atom.arguments)
      if (abs.view().abstracted_constant[c] &&
          std::find(constants.begin(), constants.end(), c) == constants.end())
        constants.push_back(c);
  }
  const model::Atom action = m.action_atoms().atom(m.action_description(a));
  const std::size_t k = sigma.num_variables();
  std::optional<std::vector<Term>> best;
  std::vector<rmdp::ConstantId> theta(k);
  std::vector<bool> used(v.num_constants(), false);
  auto consider = [&] {
    for (const AbstractAtom& atom : sigma.atoms) {
      model::Atom g{atom.predicate, {}};
      for (const Term& t : atom.arguments)
        g.arguments.push_back(t.is_variable ? theta[t.index] : t.index);
      if (!description.count(g)) return;
    }
    std::vector<Term> args;
    std::map<rmdp::ConstantId, std::uint32_t> fresh;
    for (const rmdp::ConstantId c : action.arguments) {
      if (!abs.view().abstracted_constant[c]) {
        args.push_back(Term::constant(c));
        continue;
      }
      const auto linked_to = std::find(theta.begin(), theta.end(), c);
      if (linked_to != theta.end()) {
        args.push_back(Term::variable(static_cast<std::uint32_t>(linked_to - theta.begin())));
        continue;
      }
      const auto [it, added] = fresh.emplace(c, static_cast<std::uint32_t>(k + fresh.size()));
      args.push_back(Term::variable(it->second));
    }
    if (!best || args < *best) best = args;
  };
  auto assign = [&](auto&& self, std::size_t i) -> void {
    if (i == k) return consider();
    for (const rmdp::ConstantId c : constants) {
      if (used[c] || v.constant(c).type != sigma.variable_types[i]) continue;
      used[c] = true;
      theta[i] = c;
      self(self, i + 1);
      used[c] = false;
    }
  };
  assign(assign, 0);
  REQUIRE(best);  // sigma always embeds into the description it abstracts
  return AbstractAction{action.predicate, *best};
}

}  // namespace

TEST_CASE("linked actions: the documented example, seen and unseen doors", "[linked]") {
  const LinkedModel lm;
  const Abstraction abs(lm.model, {}, linked());
  REQUIRE(abs.linked());
  CHECK(abs.state_name(abs.sigma_of(0)) == "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ nearGoal");
  // d1 is sigma's Y in state 0; d3 is not in the description: a fresh variable after X and Y.
  CHECK(linked_name(abs, 0, "goToDoorAppGoal(d1)") == "goToDoorAppGoal(Y)");
  CHECK(linked_name(abs, 0, "goToDoorAppGoal(d3)") == "goToDoorAppGoal(Z)");
  CHECK(linked_name(abs, 0, "goToEmptyAppGoal") == "goToEmptyAppGoal");
  // The same sigma with other doors: now d2 is Y and d1 the unseen one. alpha depends on s.
  REQUIRE(abs.sigma_of(1) == abs.sigma_of(0));
  CHECK(linked_name(abs, 1, "goToDoorAppGoal(d2)") == "goToDoorAppGoal(Y)");
  CHECK(linked_name(abs, 1, "goToDoorAppGoal(d1)") == "goToDoorAppGoal(Z)");
  // Two doors in different roles: the one approaching the goal is Y, the other Z, whatever their
  // names.
  CHECK(abs.state_name(abs.sigma_of(4)) ==
        "inRoom(X) ∧ seeDoor(Y) ∧ appGoal(Y) ∧ seeDoor(Z) ∧ awayGoal(Z)");
  REQUIRE(abs.sigma_of(5) == abs.sigma_of(4));
  CHECK(linked_name(abs, 4, "goToDoorAppGoal(d1)") == "goToDoorAppGoal(Y)");
  CHECK(linked_name(abs, 4, "goToDoorAwayGoal(d1)") == "goToDoorAwayGoal(Y)");
  CHECK(linked_name(abs, 4, "goToDoorAwayGoal(d2)") == "goToDoorAwayGoal(Z)");
  CHECK(linked_name(abs, 5, "goToDoorAppGoal(d3)") == "goToDoorAppGoal(Y)");
  CHECK(linked_name(abs, 5, "goToDoorAwayGoal(d1)") == "goToDoorAwayGoal(Z)");
  // A_ab: every distinct linked name, ids in name order.
  std::vector<std::string> all;
  for (AbstractActionId alpha = 0; alpha < abs.num_abstract_actions(); ++alpha)
    all.push_back(abs.action_name(alpha));
  CHECK(all == std::vector<std::string>{"goToDoorAppGoal(Y)", "goToDoorAppGoal(Z)",
                                        "goToDoorAwayGoal(W)", "goToDoorAwayGoal(Y)",
                                        "goToDoorAwayGoal(Z)", "goToEmptyAppGoal"});
  // A_alpha: the images in at least one state; d1 is in two of them (Y in state 0, Z in state 1).
  const AbstractActionId app_y = *abs.find_action("goToDoorAppGoal(Y)"),
                         app_z = *abs.find_action("goToDoorAppGoal(Z)");
  const auto ground_names = [&](AbstractActionId alpha) {
    std::vector<std::string> out;
    for (const auto a : abs.ground_actions(alpha)) out.push_back(lm.model.action_name(a));
    return out;
  };
  CHECK(ground_names(app_y) == std::vector<std::string>{"goToDoorAppGoal(d1)",
                                                        "goToDoorAppGoal(d2)",
                                                        "goToDoorAppGoal(d3)"});
  CHECK(ground_names(app_z) ==
        std::vector<std::string>{"goToDoorAppGoal(d1)", "goToDoorAppGoal(d3)"});
  // A_alpha ∩ A^s with linking, and the instantiable actions of a state.
  CHECK(names_of(abs, abs.instantiable_actions(0)) ==
        std::vector<std::string>{"goToDoorAppGoal(Y)", "goToDoorAppGoal(Z)", "goToEmptyAppGoal"});
  REQUIRE(abs.allowed_ground_actions(1, app_y).size() == 1);
  CHECK(lm.model.action_name(abs.allowed_ground_actions(1, app_y)[0]) == "goToDoorAppGoal(d2)");
  // The abstract actions of sigma: the union over its non-goal members, sigma-relative names.
  CHECK(names_of(abs, abs.abstract_actions(abs.sigma_of(0))) ==
        std::vector<std::string>{"goToDoorAppGoal(Y)", "goToDoorAppGoal(Z)", "goToEmptyAppGoal"});
  CHECK(abs.abstract_actions(abs.sigma_of(3)).empty());
}

TEST_CASE("linked actions: two symmetric doors give one linked alpha", "[linked][symmetry]") {
  for (const int order : {0, 1}) {
    INFO("declaration order " << order);
    const LinkedModel lm(order);
    const Abstraction abs(lm.model, {}, linked());
    CHECK(abs.state_name(abs.sigma_of(2)) == "inCorridor(X) ∧ seeDoor(Y) ∧ seeDoor(Z)");
    // d1 and d2 are interchangeable: both are Y, the smaller of their images under the
    // automorphism.
    CHECK(linked_name(abs, 2, "goToDoorAwayGoal(d1)") == "goToDoorAwayGoal(Y)");
    CHECK(linked_name(abs, 2, "goToDoorAwayGoal(d2)") == "goToDoorAwayGoal(Y)");
    CHECK(linked_name(abs, 2, "goToDoorAwayGoal(d3)") == "goToDoorAwayGoal(W)");
    CHECK(abs.statistics().link_searches > 0);
    // Grounding draws from the matching ground actions only, uniformly.
    const AbstractActionId away_y = *abs.find_action("goToDoorAwayGoal(Y)"),
                           away_w = *abs.find_action("goToDoorAwayGoal(W)");
    Rng rng(5);
    std::map<std::string, int> counts;
    for (int i = 0; i < 2000; ++i) {
      const Grounding g = abs.grounding(away_y, 2, rng);
      CHECK(g.kind == GroundingCase::instantiated);
      ++counts[lm.model.action_name(g.action)];
    }
    REQUIRE(counts.size() == 2);
    CHECK(counts["goToDoorAwayGoal(d1)"] == Approx(1000).margin(120));
    CHECK(counts["goToDoorAwayGoal(d2)"] == Approx(1000).margin(120));
    for (int i = 0; i < 50; ++i)
      CHECK(lm.model.action_name(abs.grounding(away_w, 2, rng).action) == "goToDoorAwayGoal(d3)");
    // In state 0 the linked goToDoorAppGoal(Y) is d1 only, never the unseen d3.
    const AbstractActionId app_y = *abs.find_action("goToDoorAppGoal(Y)");
    for (int i = 0; i < 50; ++i)
      CHECK(lm.model.action_name(abs.grounding(app_y, 0, rng).action) == "goToDoorAppGoal(d1)");
    // An alpha of another sigma falls back to A^s.
    CHECK(abs.grounding(away_y, 0, rng).fallback());
  }
}

TEST_CASE("linked actions do not depend on declaration order or labelling", "[linked]") {
  const LinkedModel a(0), b(1);
  for (const Semantics semantics : {Semantics::variant, Semantics::core}) {
    const Abstraction x(a.model, {}, linked(semantics)), y(b.model, {}, linked(semantics));
    REQUIRE(x.num_abstract_actions() == y.num_abstract_actions());
    for (rmdp::StateId s = 0; s < x.num_states(); ++s)
      for (const rmdp::ActionId act : a.model.allowed_actions(s))
        CHECK(x.action_name(x.alpha_of(s, act)) == y.action_name(y.alpha_of(s, act)));
  }
}

TEST_CASE("linked actions under core semantics: a folded constant is not in the description",
          "[linked][core]") {
  const LinkedModel lm;
  const Abstraction abs(lm.model, {}, linked(Semantics::core));
  // seeDoor(d3) folds onto seeDoor(d1) ∧ appGoal(d1): d3 has no variable of sigma, so it is fresh.
  CHECK(abs.state_name(abs.sigma_of(6)) == "inCorridor(X) ∧ seeDoor(Y) ∧ appGoal(Y)");
  CHECK(linked_name(abs, 6, "goToDoorAppGoal(d1)") == "goToDoorAppGoal(Y)");
  CHECK(linked_name(abs, 6, "goToDoorAwayGoal(d3)") == "goToDoorAwayGoal(Z)");
  // Two doors seen from the corridor fold to one, and either is a copy of it: both are Y.
  CHECK(abs.state_name(abs.sigma_of(2)) == "inCorridor(X) ∧ seeDoor(Y)");
  CHECK(linked_name(abs, 2, "goToDoorAwayGoal(d1)") == "goToDoorAwayGoal(Y)");
  CHECK(linked_name(abs, 2, "goToDoorAwayGoal(d2)") == "goToDoorAwayGoal(Y)");
  CHECK(linked_name(abs, 2, "goToDoorAwayGoal(d3)") == "goToDoorAwayGoal(Z)");
}

TEST_CASE("linked actions: the per-pair map, and the per-action map only in fresh mode",
          "[linked][api]") {
  const LinkedModel lm;
  const Abstraction fresh(lm.model), abs(lm.model, {}, linked());
  CHECK_FALSE(fresh.linked());
  CHECK(abs.num_actions() == lm.model.num_actions());
  CHECK(abs.pair_map().size() == lm.model.num_pairs());
  CHECK_THROWS_AS(abs.alpha_of(rmdp::ActionId{0}), std::logic_error);
  CHECK_THROWS_WITH(abs.action_map(), Contains("alpha_of(s, a)"));
  // Only the model's pairs are abstracted: goToEmptyAppGoal is not allowed in state 1.
  CHECK_THROWS_WITH(abs.alpha_of(1, lm.action("goToEmptyAppGoal")),
                    Contains("not allowed in state 1"));
  for (rmdp::StateId s = 0; s < lm.model.num_states(); ++s) {
    const auto allowed = lm.model.allowed_actions(s);
    for (std::size_t j = 0; j < allowed.size(); ++j) {
      const std::size_t pair = lm.model.pair_begin(s) + j;
      CHECK(abs.alpha_of_pair(pair) == abs.alpha_of(s, allowed[j]));
      // Fresh mode unchanged: alpha depends on the action alone, and the pair map agrees.
      CHECK(fresh.alpha_of(s, allowed[j]) == fresh.alpha_of(allowed[j]));
      CHECK(fresh.alpha_of_pair(pair) == fresh.alpha_of(allowed[j]));
      // Linked and fresh alpha name the same predicate.
      CHECK(abs.action(abs.alpha_of_pair(pair)).predicate ==
            fresh.action(fresh.alpha_of(allowed[j])).predicate);
    }
  }
  CHECK(fresh.action_name(fresh.alpha_of(lm.action("goToDoorAppGoal(d3)"))) ==
        "goToDoorAppGoal(X)");
  // Abstract states are the same in both modes.
  REQUIRE(abs.num_abstract_states() == fresh.num_abstract_states());
  for (rmdp::StateId s = 0; s < lm.model.num_states(); ++s)
    CHECK(abs.sigma_of(s) == fresh.sigma_of(s));
}

TEST_CASE("linked actions agree with the brute-force definition on random navigation states",
          "[linked][random]") {
  // Many doors: mostly distinct descriptions. Few doors: the same raw patterns recur, so the cached
  // results of the search are used too.
  const auto check = [](const test::Bases& b, std::size_t n, std::size_t max_doors) {
    for (const Semantics semantics : {Semantics::variant, Semantics::core}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        INFO("up to " << max_doors << " doors, semantics " << to_string(semantics) << ", seed "
                      << seed);
        const model::TabularRmdp m = test::random_navigation(b, n, seed, max_doors, true);
        const Abstraction abs(m, {}, linked(semantics));
        std::size_t linked_args = 0, fresh_args = 0;
        for (rmdp::StateId s = 0; s < m.num_states(); ++s) {
          for (const rmdp::ActionId a : m.allowed_actions(s)) {
            const AbstractAction expected = oracle(abs, s, a);
            const AbstractAction& got = abs.action(abs.alpha_of(s, a));
            INFO("state " << m.state_name(s) << ", action " << m.action_name(a) << ": "
                          << to_string(got, *b.vocabulary) << " vs "
                          << to_string(expected, *b.vocabulary));
            CHECK(got == expected);
            for (const Term& t : got.arguments)
              (t.index < abs.state(abs.sigma_of(s)).num_variables() ? linked_args : fresh_args) +=
                  t.is_variable;
          }
        }
        // The sample meets both cases, and symmetric descriptions that need the search.
        CHECK(linked_args > 0);
        CHECK(fresh_args > 0);
        CHECK(abs.statistics().link_searches > 0);
      }
    }
  };
  check(test::Bases(test::random_navigation_vocabulary(2, 8)), 300, 5);
  check(test::Bases(test::random_navigation_vocabulary(1, 3)), 150, 3);
}

TEST_CASE("linked actions: the abstract environment grounds linked alpha",
          "[linked][environment]") {
  const test::Navigation nav;
  const Abstraction abs(nav.model, {}, linked());
  model::TabularEnvironment concrete(nav.model);
  AbstractEnvironment env(abs, concrete, 2, AbstractActionSet::current_state);
  learn::SarsaLambda sarsa(env.num_states(), env.num_actions());
  Rng rng(2);
  env.reset(2);
  std::size_t goals = 0;
  for (int e = 0; e < 200; ++e) goals += sarsa.run_episode(env, rng).goal_reached;
  CHECK(goals == 200);
  CHECK(env.statistics().fallbacks == 0);  // only the current state's linked alpha are offered
  // Step by step: every instantiated grounding is an a whose linked alpha in s is the chosen one.
  AbstractEnvironment members(abs, concrete, 3);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const rmdp::StateId sigma = members.reset(seed);
    const rmdp::StateId s = members.ground_state();
    const auto allowed = members.allowed_actions(sigma);
    REQUIRE_FALSE(allowed.empty());
    const AbstractActionId alpha = allowed[seed % allowed.size()];
    members.step(alpha);
    const Grounding& g = members.last_grounding();
    if (g.fallback()) {
      CHECK(abs.allowed_ground_actions(s, alpha).empty());
    } else {
      CHECK(abs.alpha_of(s, g.action) == alpha);
    }
  }
  CHECK(members.statistics().total() == 60);
}

TEST_CASE("linked actions on the keys-and-doors domain: pickup and unlock link, move stays fresh",
          "[linked][domain]") {
  const domain::CompiledTask task = domain::compile(domain::check(
      dsl::parse_file(std::filesystem::path(RMDP_SOURCE_DIR) / "domains" / "keys_doors.rmdp")));
  const Abstraction abs = abstract_task(task, linked());
  const model::TabularRmdp& m = task.model;
  std::set<std::string> predicates_linked;
  std::size_t pickups = 0, unlocks = 0;
  for (rmdp::StateId s = 0; s < m.num_states(); ++s) {
    const auto allowed = m.allowed_actions(s);
    const std::size_t k = abs.state(abs.sigma_of(s)).num_variables();
    for (std::size_t j = 0; j < allowed.size(); ++j) {
      const AbstractAction& alpha = abs.action(abs.alpha_of_pair(m.pair_begin(s) + j));
      const std::string name = m.vocabulary().predicate(alpha.predicate).name;
      REQUIRE(alpha.arguments.size() == 1);
      INFO(m.state_name(s) << ": " << m.action_name(allowed[j]) << " -> "
                           << abs.action_name(abs.alpha_of_pair(m.pair_begin(s) + j)));
      // pickup(K) needs key_here(K), unlock(D) next_to_door(D): both constants are in the
      // description, so alpha names sigma's variable; a direction never is.
      if (name == "move")
        CHECK(alpha.arguments[0].index == k);
      else
        CHECK(alpha.arguments[0].index < k);
      pickups += name == "pickup";
      unlocks += name == "unlock";
    }
  }
  CHECK(pickups > 0);
  CHECK(unlocks > 0);
  // The abstract states, and hence their partition, do not depend on the action variables.
  CHECK(verify_partition(abs).agrees_with_map());
  const Abstraction fresh = abstract_task(task);
  CHECK(abs.num_abstract_states() == fresh.num_abstract_states());
  CHECK(abs.num_abstract_actions() >= fresh.num_abstract_actions());
}
