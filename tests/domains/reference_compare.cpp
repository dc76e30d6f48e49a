#include "reference_compare.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rmdp/2_front_end/ppddl/ppddl.hpp"
#include "rmdp/4_learning/eval/goal_probability.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "support/test_support.hpp"

namespace rmdp::test {

CompiledProblem compile_ppddl(const std::filesystem::path& domain_file,
                              const std::filesystem::path& problem_file) {
  domain::Domain d = domain::check(ppddl::load(domain_file, problem_file));
  domain::CompiledTask task = domain::compile(d);
  return {std::move(d), std::move(task)};
}

namespace {

std::string compiled_key(const model::TabularRmdp& model, StateId s,
                         const std::set<std::string>& fluents) {
  std::vector<std::string> atoms;
  for (const AtomId id : model.state_description(s).atoms()) {
    const model::Atom atom = model.state_atoms().atom(id);
    if (fluents.count(model.vocabulary().predicate(atom.predicate).name) != 0)
      atoms.push_back(atom_text(model.vocabulary(), atom));
  }
  return make_state_key(std::move(atoms));
}

/// The reference's and the compiled successors of one ground action, as text for a failure.
std::string describe(const ReferenceMdp& ref,
                     const std::map<std::pair<std::size_t, long long>, double>& got,
                     const std::map<std::pair<std::size_t, long long>, double>& expected) {
  std::ostringstream text;
  for (const auto& [t, p] : got)
    text << "  " << p << " -> " << ref.keys[t.first] << " reward " << t.second * 1e-9 << '\n';
  text << "expected\n";
  for (const auto& [t, p] : expected)
    text << "  " << p << " -> " << ref.keys[t.first] << " reward " << t.second * 1e-9 << '\n';
  return text.str();
}

long long reward_key(double r) {
  return std::llround(r * 1e9);
}

}  // namespace

void check_against_reference(const CompiledProblem& compiled, const ReferenceMdp& ref) {
  const model::TabularRmdp& model = compiled.task.model;
  std::set<std::string> fluents;
  for (const PredicateId p : compiled.domain.fluents())
    fluents.insert(compiled.domain.vocabulary->predicate(p).name);

  REQUIRE(model.num_states() == ref.keys.size());
  std::vector<std::size_t> to_ref(model.num_states());
  std::set<std::size_t> seen;
  for (StateId s = 0; s < model.num_states(); ++s) {
    const std::string key = compiled_key(model, s, fluents);
    INFO("compiled state " << s << ": " << key);
    const auto it = ref.index.find(key);
    REQUIRE(it != ref.index.end());
    REQUIRE(seen.insert(it->second).second);
    to_ref[s] = it->second;
  }
  CHECK(model.discount() == Approx(ref.discount));
  const auto b0 = model.initial_distribution();
  for (StateId s = 0; s < model.num_states(); ++s)
    CHECK(b0[s] == Approx(to_ref[s] == ref.initial ? 1.0 : 0.0).margin(1e-12));

  std::size_t mismatches = 0;
  for (StateId s = 0; s < model.num_states(); ++s) {
    const std::size_t r = to_ref[s];
    INFO("state " << ref.keys[r]);
    CHECK(model.is_goal(s) == ref.goal[r]);
    if (ref.goal[r]) continue;
    std::set<std::string> compiled_names, reference_names;
    for (const auto& [name, outcomes] : ref.actions[r]) reference_names.insert(name);
    const auto allowed = model.allowed_actions(s);
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      const std::string name = atom_text(
          model.vocabulary(), model.action_atoms().atom(model.action_description(allowed[k])));
      compiled_names.insert(name);
      const auto expected_it = ref.actions[r].find(name);
      if (expected_it == ref.actions[r].end()) continue;  // reported by the name sets below
      std::map<std::pair<std::size_t, long long>, double> got, expected;
      for (const model::Outcome& o : model.outcomes(model.pair_begin(s) + k))
        got[{to_ref[o.state], reward_key(o.reward)}] += o.probability;
      for (const ReferenceOutcome& o : expected_it->second)
        expected[{o.next, reward_key(o.reward)}] += o.probability;
      bool same = got.size() == expected.size();
      for (const auto& [t, p] : expected) {
        const auto g = got.find(t);
        same = same && g != got.end() && std::abs(g->second - p) < 1e-9;
      }
      if (!same) {
        ++mismatches;
        INFO("action " << name << " has outcomes\n" << describe(ref, got, expected));
        CHECK(same);
      }
    }
    CHECK(compiled_names == reference_names);
  }
  CHECK(mismatches == 0);

  const double v_star = eval::initial_value(model, eval::value_iteration(model).values);
  CHECK(v_star == Approx(reference_values(ref)[ref.initial]).margin(1e-9));
  CHECK(eval::max_goal_probability(model, 1e-13).from_initial ==
        Approx(reference_maxprob(ref)[ref.initial]).margin(1e-9));
}

}  // namespace rmdp::test
