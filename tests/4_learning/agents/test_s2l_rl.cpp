// Algorithm 4 (S2L-RL) rule by rule: which tables an episode updates for each followed policy, and
// how an abstract action is grounded (Section 3.2) when A_alpha ∩ A^s is a strict subset of A^s,
// and when it is empty.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "agents_fixture.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/gridworld/gridworld.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/agents/evaluation.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/4_learning/agents/s2l_rl.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"

using namespace rmdp;
using rmdp::ActionId;
using rmdp::StateId;
using rmdp::test::exact_parameters;
using rmdp::test::identity_settings;
namespace fs = std::filesystem;

namespace {

// Two non-goal cells that abstract to one sigma = at(X), and a goal:
//   s0 = at(c0): A^s = {goToDoor(d1), goToDoor(d2), stay}; the doors enter the goal, stay stays.
//   s1 = at(c1): A^s = {stay, wait}, both lead to s0.
//   s2 = done: the goal, R = 1.
// goToDoor(d3) is allowed nowhere. With alpha = goToDoor(X): A_alpha = {d1, d2, d3},
// A_alpha ∩ A^{s0} = {d1, d2} (a strict subset of A^{s0}) and A_alpha ∩ A^{s1} = {} (fallback).
struct DoorsModel {
  static constexpr ActionId door1 = 0, door2 = 1, door3 = 2, stay = 3, wait = 4;
  static constexpr StateId s0 = 0, s1 = 1, goal = 2;

  std::shared_ptr<model::Vocabulary> vocabulary = std::make_shared<model::Vocabulary>();
  model::TabularRmdp model;

  DoorsModel() : model(build(*vocabulary, vocabulary)) {}

  static model::TabularRmdp build(model::Vocabulary& v,
                                  const std::shared_ptr<model::Vocabulary>& shared) {
    const rmdp::TypeId cell = v.add_type("cell");
    const rmdp::TypeId door = v.add_type("door");
    const rmdp::ConstantId c0 = v.add_constant("c0", cell);
    const rmdp::ConstantId c1 = v.add_constant("c1", cell);
    std::vector<rmdp::ConstantId> doors;
    for (const char* d : {"d1", "d2", "d3"}) doors.push_back(v.add_constant(d, door));
    const rmdp::PredicateId at = v.add_predicate("at", model::PredicateKind::state, {cell});
    const rmdp::PredicateId done = v.add_predicate("done", model::PredicateKind::state, {});
    const rmdp::PredicateId go = v.add_predicate("goToDoor", model::PredicateKind::action, {door});
    const rmdp::PredicateId stay_p = v.add_predicate("stay", model::PredicateKind::action, {});
    const rmdp::PredicateId wait_p = v.add_predicate("wait", model::PredicateKind::action, {});
    auto states = std::make_shared<model::HerbrandBase>(shared, model::PredicateKind::state);
    auto actions = std::make_shared<model::HerbrandBase>(shared, model::PredicateKind::action);
    model::TabularRmdpBuilder b(states, actions);
    b.add_state(model::StateDescription{states->id({at, {c0}})});
    b.add_state(model::StateDescription{states->id({at, {c1}})});
    b.add_state(model::StateDescription{states->id({done, {}})}, 1.0, true);
    for (rmdp::ConstantId d : doors) b.add_action(actions->id({go, {d}}));
    b.add_action(actions->id({stay_p, {}}));
    b.add_action(actions->id({wait_p, {}}));
    b.add_transition(s0, door1, goal, 1.0);
    b.add_transition(s0, door2, goal, 1.0);
    b.add_transition(s0, stay, s0, 1.0);
    b.add_transition(s1, stay, s0, 1.0);
    b.add_transition(s1, wait, s0, 1.0);
    b.set_initial({0.5, 0.5, 0.0});
    b.set_discount(0.95);
    b.set_horizon(50);
    return b.build();
  }
};

// Forwards to a TabularEnvironment and records every (s, a) applied.
class RecordingEnvironment {
 public:
  explicit RecordingEnvironment(model::TabularEnvironment& env) : env_(&env) {}
  std::size_t num_states() const { return env_->num_states(); }
  std::size_t num_actions() const { return env_->num_actions(); }
  std::span<const ActionId> allowed_actions(StateId s) const { return env_->allowed_actions(s); }
  StateId reset(std::uint64_t seed) { return state_ = env_->reset(seed); }
  StateId reset() { return state_ = env_->reset(); }
  model::StepResult step(ActionId a) {
    taken_.emplace_back(state_, a);
    const model::StepResult r = env_->step(a);
    state_ = r.state;
    return r;
  }
  const std::vector<std::pair<StateId, ActionId>>& taken() const { return taken_; }
  void clear() { taken_.clear(); }

 private:
  model::TabularEnvironment* env_;
  StateId state_ = 0;
  std::vector<std::pair<StateId, ActionId>> taken_;
};
static_assert(model::Environment<RecordingEnvironment>);

std::vector<double> table(const learn::QFunction& q) {
  return {q.data(), q.data() + q.num_entries()};
}

// Counts per (state, action) of what the environment saw.
struct Counts {
  std::size_t n[3][5] = {};
  explicit Counts(const RecordingEnvironment& env) {
    for (const auto& [s, a] : env.taken()) ++n[s][a];
  }
  std::size_t in(StateId s) const {
    std::size_t sum = 0;
    for (std::size_t c : n[s]) sum += c;
    return sum;
  }
};

// Follows policy j greedily (epsilon = 0) for `episodes` episodes, in which the greedy abstract
// action of sigma = at(X) must be goToDoor(X), and checks grounding(goToDoor(X), s) of Section 3.2:
// in s0 uniform over A_alpha ∩ A^{s0} = {d1, d2}, never `stay` although it is in A^{s0}; in s1,
// where the intersection is empty, uniform over A^{s1} = {stay, wait}, counted as a fallback.
//
// The bounds hold for the fixed seeds with a wide margin, and a learner that drew over A^s in s0
// (stay with probability 1/3 per draw) would draw `stay` at least once among the several hundred
// s0 draws except with probability (2/3)^300 < 1e-52.
void check_grounding(agents::S2lRl& learner, std::size_t j, RecordingEnvironment& env, Rng& rng) {
  env.clear();
  std::size_t groundings = 0, fallbacks = 0, steps = 0;
  const int episodes = 600;
  for (int episode = 0; episode < episodes; ++episode) {
    const agents::EpisodeStatistics e = learner.run_episode_following(env, j, rng);
    REQUIRE(e.goal_reached);
    groundings += e.groundings;
    fallbacks += e.grounding_fallbacks;
    steps += e.steps;
    CHECK(e.absent_fallbacks == 0);
  }
  const Counts c(env);
  INFO("s0: d1 " << c.n[0][DoorsModel::door1] << ", d2 " << c.n[0][DoorsModel::door2] << ", stay "
                 << c.n[0][DoorsModel::stay] << "; s1: stay " << c.n[1][DoorsModel::stay]
                 << ", wait " << c.n[1][DoorsModel::wait]);
  // Each episode ends with one door from s0, after one step from s1 in about half of them.
  REQUIRE(c.in(DoorsModel::s0) >= 300);
  CHECK(c.n[0][DoorsModel::stay] == 0);
  CHECK(c.n[0][DoorsModel::door3] == 0);
  CHECK(c.n[0][DoorsModel::door1] + c.n[0][DoorsModel::door2] == c.in(DoorsModel::s0));
  CHECK(c.in(DoorsModel::s0) == static_cast<std::size_t>(episodes));
  // Uniform over the two doors: mean 1/2, standard deviation below 0.03 for n >= 300.
  const double share =
      static_cast<double>(c.n[0][DoorsModel::door1]) / static_cast<double>(c.in(DoorsModel::s0));
  CHECK(share == Approx(0.5).margin(0.12));
  // The fallback over A^{s1}.
  REQUIRE(c.in(DoorsModel::s1) >= 150);
  const double stays =
      static_cast<double>(c.n[1][DoorsModel::stay]) / static_cast<double>(c.in(DoorsModel::s1));
  CHECK(stays == Approx(0.5).margin(0.15));
  CHECK(groundings == c.in(DoorsModel::s0));
  CHECK(fallbacks == c.in(DoorsModel::s1));
  CHECK(steps == env.taken().size());
}

}  // namespace

TEST_CASE("the doors model abstracts both cells to one sigma with goToDoor(X), stay and wait",
          "[s2l][grounding]") {
  const DoorsModel m;
  const abstraction::Abstraction a(m.model);
  REQUIRE(a.sigma_of(DoorsModel::s0) == a.sigma_of(DoorsModel::s1));
  const abstraction::AbstractActionId go = *a.find_action("goToDoor(X)");
  CHECK(a.abstract_actions(a.sigma_of(DoorsModel::s0)).size() == 3);
  CHECK(a.ground_actions(go).size() == 3);
  CHECK(a.allowed_ground_actions(DoorsModel::s0, go).size() == 2);
  CHECK(m.model.allowed_actions(DoorsModel::s0).size() == 3);
  CHECK(a.allowed_ground_actions(DoorsModel::s1, go).empty());
}

TEST_CASE("S2L-RL grounds pi_ab's action over A_alpha ∩ A^s, and over A^s where that is empty",
          "[s2l][grounding]") {
  const DoorsModel m;
  const abstraction::Abstraction a(m.model);
  const abstraction::AbstractStateId sigma = a.sigma_of(DoorsModel::s0);
  const abstraction::AbstractActionId go = *a.find_action("goToDoor(X)");
  agents::S2lParameters p = exact_parameters();
  p.sarsa.epsilon = 0.0;  // every step follows the chosen policy; ties in Q explore for pi_c
  p.sarsa.learning_rate = 0.3;
  agents::S2lRl learner(a, p);
  const std::uint64_t seed = 2718;
  INFO("seed " << seed);
  model::TabularEnvironment base(m.model, seed);
  RecordingEnvironment env(base);
  Rng rng(derive_seed(seed, 1));
  // pi_c episodes teach Q_ab that goToDoor(X) (R = 1 at once) beats stay and wait (gamma later).
  for (int episode = 0; episode < 300; ++episode) learner.run_episode_following(env, 0, rng);
  const learn::QFunction& q_ab = learner.abstract_level().q();
  for (const abstraction::AbstractActionId alpha : a.abstract_actions(sigma))
    if (alpha != go) REQUIRE(q_ab(sigma, alpha) < q_ab(sigma, go));
  const std::vector<double> learned = table(q_ab);
  check_grounding(learner, 1, env, rng);
  CHECK(table(q_ab) == learned);  // pi_ab episodes leave Q_ab, hence pi_ab's greedy alpha, alone
}

TEST_CASE(
    "S2L-RL grounds a past policy's action over A_alpha ∩ A^s, and over A^s where that is empty",
    "[s2l][grounding][past]") {
  const DoorsModel m;
  const abstraction::Abstraction a(m.model);
  std::vector<std::vector<abstraction::AbstractActionId>> greedy(a.num_abstract_states());
  greedy[a.sigma_of(DoorsModel::s0)] = {*a.find_action("goToDoor(X)")};
  agents::S2lParameters p = exact_parameters();
  p.sarsa.epsilon = 0.0;
  agents::S2lRl learner(a, p, {agents::PastPolicy("doors", greedy, a.num_abstract_actions())});
  const std::uint64_t seed = 31;
  INFO("seed " << seed);
  model::TabularEnvironment base(m.model, seed);
  RecordingEnvironment env(base);
  Rng rng(derive_seed(seed, 1));
  check_grounding(learner, 2, env, rng);
}

TEST_CASE("Algorithm 4 updates Q in every episode and Q_ab only in those that follow pi_c",
          "[s2l][updates]") {
  const DoorsModel m;
  const abstraction::Abstraction a(m.model);
  std::vector<std::vector<abstraction::AbstractActionId>> greedy(a.num_abstract_states());
  greedy[a.sigma_of(DoorsModel::s0)] = {*a.find_action("stay")};
  agents::S2lParameters p = exact_parameters();
  // Q_0 != 0 with R = 0 before the goal: every step's TD error at either level is non-zero, so a
  // table that is updated in an episode does move.
  p.sarsa.initial_q = 0.5;
  p.initial_temperature = 0.0;  // uniform selection at first: every policy is followed
  p.temperature_step = 0.01;
  agents::S2lRl learner(a, p, {agents::PastPolicy("stay", greedy, a.num_abstract_actions())});
  REQUIRE(learner.num_policies() == 3);
  const std::uint64_t seed = 99;
  INFO("seed " << seed);
  model::TabularEnvironment env(m.model, seed);
  Rng rng(derive_seed(seed, 1));

  SECTION("run_episode_following: pi_c moves Q and Q_ab, pi_ab and a past policy move Q only") {
    for (int round = 0; round < 10; ++round)
      for (std::size_t j : {0, 1, 2, 0, 2, 1}) {
        INFO("round " << round << ", policy " << j);
        const std::vector<double> q = table(learner.concrete().q());
        const std::vector<double> q_ab = table(learner.abstract_level().q());
        const agents::EpisodeStatistics e = learner.run_episode_following(env, j, rng);
        CHECK(e.policy == agents::S2lRl::kind(j));
        CHECK(table(learner.concrete().q()) != q);
        if (j == 0)
          CHECK(table(learner.abstract_level().q()) != q_ab);
        else
          CHECK(table(learner.abstract_level().q()) == q_ab);
      }
    for (std::size_t j = 0; j < 3; ++j) CHECK(learner.selector().count(j) == 0);  // W untouched
  }

  SECTION("run_episode: the selected policy decides the updates, and only its W_j is recorded") {
    std::size_t followed[3] = {};
    for (int episode = 0; episode < 90; ++episode) {
      INFO("episode " << episode);
      const std::vector<double> q = table(learner.concrete().q());
      const std::vector<double> q_ab = table(learner.abstract_level().q());
      std::vector<std::size_t> counts;
      for (std::size_t j = 0; j < 3; ++j) counts.push_back(learner.selector().count(j));
      const agents::EpisodeStatistics e = learner.run_episode(env, rng);
      const std::size_t j = e.policy == agents::PolicyKind::concrete   ? 0
                            : e.policy == agents::PolicyKind::abstract ? 1
                                                                       : 2;
      ++followed[j];
      CHECK(table(learner.concrete().q()) != q);
      if (j == 0)
        CHECK(table(learner.abstract_level().q()) != q_ab);
      else
        CHECK(table(learner.abstract_level().q()) == q_ab);
      for (std::size_t k = 0; k < 3; ++k)
        CHECK(learner.selector().count(k) == counts[k] + (k == j ? 1 : 0));
    }
    for (std::size_t j = 0; j < 3; ++j) CHECK(followed[j] >= 10);
  }
}

// Against identities and the optimum: following pi_c alone is Sarsa(lambda); over the identity
// abstraction Q_ab is Q; past policies are followed and their gaps counted.

TEST_CASE("S2L-RL following pi_c alone is Sarsa(lambda), bit for bit", "[s2l][identity]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.1);
  const abstraction::Abstraction abstraction(model);
  const std::uint64_t seed = 42;
  INFO("seed " << seed);
  model::TabularEnvironment env_a(model, seed), env_b(model, seed);
  Rng rng_a(seed + 1), rng_b(seed + 1);
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), exact_parameters().sarsa);
  agents::S2lRl s2l(abstraction, exact_parameters());
  for (int episode = 0; episode < 40; ++episode) {
    const learn::EpisodeRecord a = sarsa.run_episode(env_a, rng_a);
    const agents::EpisodeStatistics b = s2l.run_episode_following(env_b, 0, rng_b);
    REQUIRE(a.steps == b.steps);
    REQUIRE(a.discounted_return == b.discounted_return);
    CHECK(b.policy == agents::PolicyKind::concrete);
  }
  for (std::size_t i = 0; i < sarsa.q().num_entries(); ++i)
    REQUIRE(sarsa.q().data()[i] == s2l.concrete().q().data()[i]);
  CHECK(s2l.selector().count(0) == 0);  // run_episode_following does not touch W
}

TEST_CASE("passive abstraction over the identity abstraction learns exactly the concrete Q",
          "[passive][identity]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.1);
  const abstraction::Abstraction identity(model, {}, identity_settings());
  REQUIRE(identity.num_abstract_states() == model.num_states());
  REQUIRE(identity.num_abstract_actions() == model.num_actions());
  const std::uint64_t seed = 7;
  // Q_0 != 0 as well: then gamma Q(s', .) is not 0 at a goal, so bootstrapping there at either
  // level would part the two tables.
  const double initial_q = GENERATE(0.0, 0.5);
  INFO("seed " << seed << ", Q_0 " << initial_q);
  model::TabularEnvironment env(model, seed);
  Rng rng(seed + 1);
  agents::S2lParameters p = exact_parameters();
  p.sarsa.initial_q = initial_q;
  agents::S2lRl learner(identity, p);
  for (int episode = 0; episode < 30; ++episode) learner.run_episode_following(env, 0, rng);
  const learn::QFunction& q = learner.concrete().q();
  const learn::QFunction& q_ab = learner.abstract_level().q();
  double largest = 0.0;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s)
    for (rmdp::ActionId a : model.allowed_actions(s)) {
      REQUIRE(q_ab(identity.sigma_of(s), identity.alpha_of(s, a)) == q(s, a));
      largest = std::max(largest, std::abs(q(s, a) - initial_q));
    }
  CHECK(largest > 0.0);  // something was learned
}

TEST_CASE("S2L-RL follows a past policy greedily and falls back where it knows no sigma",
          "[s2l][past]") {
  const model::TabularRmdp model = gridworld::make_default_gridworld(0.0);
  abstraction::AbstractionSettings cells_only;
  cells_only.abstracted_types = std::vector<std::string>{"cell"};
  const abstraction::Abstraction a(model, {}, cells_only);
  // Past policy 1 knows every sigma and always says the first abstract action; past policy 2 knows
  // none.
  std::vector<std::vector<abstraction::AbstractActionId>> all(a.num_abstract_states()),
      none(a.num_abstract_states());
  for (abstraction::AbstractStateId sigma = 0; sigma < a.num_abstract_states(); ++sigma)
    if (!a.abstract_actions(sigma).empty()) all[sigma] = {a.abstract_actions(sigma)[0]};
  std::vector<agents::PastPolicy> past{agents::PastPolicy("first", all, a.num_abstract_actions()),
                                       agents::PastPolicy("empty", none, a.num_abstract_actions())};
  agents::S2lParameters p = exact_parameters();
  p.sarsa.epsilon = 0.0;  // greedy: every step follows the chosen policy
  agents::S2lRl learner(a, p, past);
  CHECK(learner.num_policies() == 4);
  model::TabularEnvironment env(model, 5);
  env.set_horizon(50);
  Rng rng(6);
  const agents::EpisodeStatistics known = learner.run_episode_following(env, 2, rng);
  CHECK(known.policy == agents::PolicyKind::past);
  CHECK(known.past_index == 0);
  CHECK(known.absent_fallbacks == 0);
  CHECK(known.groundings + known.grounding_fallbacks == known.steps);
  const agents::EpisodeStatistics unknown = learner.run_episode_following(env, 3, rng);
  CHECK(unknown.past_index == 1);
  CHECK(unknown.absent_fallbacks == unknown.steps);
  CHECK(unknown.groundings == 0);
  CHECK_THROWS_AS(learner.run_episode_following(env, 4, rng), std::invalid_argument);
  // A past policy bound to another abstraction (one sigma more) is refused.
  std::vector<agents::PastPolicy> wrong{agents::PastPolicy(
      "wrong", std::vector<std::vector<abstraction::AbstractActionId>>(a.num_abstract_states() + 1),
      a.num_abstract_actions())};
  CHECK_THROWS_AS(agents::S2lRl(a, p, wrong), std::invalid_argument);
}

TEST_CASE("S2L-RL's greedy concrete policy comes within 2% of V* on keys and doors",
          "[s2l][learning]") {
  const domain::CompiledTask task = domain::compile(
      domain::load_domain(fs::path(RMDP_SOURCE_DIR) / "domains" / "keys_doors.rmdp"));
  const abstraction::Abstraction a = abstraction::abstract_task(task);
  const double v_star = eval::initial_value(task.model, eval::value_iteration(task.model).values);
  const std::uint64_t seed = 2026;
  INFO("seed " << seed << ", V* " << v_star);
  double mean = 0.0;
  const int runs = 5;
  for (int run = 0; run < runs; ++run) {
    model::TabularEnvironment env(task.model, derive_seed(seed, 2 * run));
    Rng rng(derive_seed(seed, 2 * run + 1));
    agents::S2lRl learner(a, agents::S2lParameters{});
    for (int episode = 0; episode < 3000; ++episode) learner.run_episode(env, rng);
    const double v = agents::policy_value(
        task.model, agents::greedy_distribution(task.model, learner.concrete().q()));
    INFO("run " << run << " V(greedy concrete) " << v);
    CHECK(v <= v_star + 1e-9);
    mean += v / runs;
  }
  CHECK(mean >= 0.98 * v_star);
}

TEST_CASE("tau0 unset is the paper's: 10 when past policies are reused, 0 without",
          "[s2l][defaults]") {
  const DoorsModel m;
  const abstraction::Abstraction a(m.model);
  const std::vector<std::vector<abstraction::AbstractActionId>> greedy(a.num_abstract_states());
  const agents::PastPolicy past("past", greedy, a.num_abstract_actions());
  agents::S2lParameters p;
  CHECK_FALSE(p.initial_temperature.has_value());
  CHECK(agents::S2lRl(a, p).selector().temperature() == 0.0);
  CHECK(agents::S2lRl(a, p, {past}).selector().temperature() == 10.0);
  CHECK(p.initial_temperature_for(0) == 0.0);
  CHECK(p.initial_temperature_for(2) == 10.0);
  p.initial_temperature = 3.0;  // a value given is kept, with or without reuse
  CHECK(agents::S2lRl(a, p).selector().temperature() == 3.0);
  CHECK(agents::S2lRl(a, p, {past}).selector().temperature() == 3.0);
}
