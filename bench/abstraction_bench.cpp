// Abstraction speed: abstracting ~10^5 ground states (target: under 2 s) and
// verifying the partition of each shipped domain (target: under 5 s).
//
//   rmdp_abstraction_bench [--grid W] [--synthetic N] [--synthetic-plain N] [--no-shipped]
//   [--no-verify]
//                          [--repetitions R]
//
// 1. The generated domain of the compile benchmark (a W x W grid, W = 317: 100489 states),
//    compiled through Prolog (not timed), then abstracted and verified.
// 2. N synthetic navigation-like states built directly as descriptions (no Prolog), with up to six
//    seen doors related to each other and to the goal, so that almost every state has its own raw
//    pattern and needs a canonical labelling of its own. Their verification under plain
//    substitution (every quotient of every sigma) runs on --synthetic-plain states (default
//    2*10^4). The same states with goToDoor(d) actions (each seen door and one random door per
//    state) are abstracted with fresh and with linked action variables (not verified again: same
//    states).
// 3. The shipped domains (blocksworld, keys_doors): abstraction and verification.
// Speed goals are checked here, never in unit tests (docs/performance.md).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "generated_domain.hpp"
#include "rmdp/0_base/base/random.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"

using namespace rmdp;
using namespace rmdp::abstraction;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Process CPU time: the figures are CPU seconds, robust on a shared machine (wall time is printed
// too).
double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

bool verify = true;

struct Timing {
  double best = 1e300;
  void add(double s) { best = std::min(best, s); }
};

void report(const char* what, const Abstraction& abs, double abstract_s, double wall_s,
            const PartitionReport* r, double verify_s) {
  std::printf(
      "%-28s |S| = %7zu  |S_ab| = %6zu  |A_ab| = %3zu  pairs %7zu  patterns %7zu  max leaves %3zu  "
      "link searches %6zu  "
      "abstract %.3f s CPU (%.2f us/state, wall %.3f s)",
      what, abs.num_states(), abs.num_abstract_states(), abs.num_abstract_actions(),
      abs.model().num_pairs(), abs.statistics().distinct_patterns,
      abs.statistics().max_search_leaves, abs.statistics().link_searches, abstract_s,
      1e6 * abstract_s / static_cast<double>(abs.num_states()), wall_s);
  if (r)
    std::printf("  verify %.3f s CPU: %s", verify_s,
                r->is_partition() ? "partition" : "NOT a partition");
  std::printf("\n");
}

void measure(const char* what, const model::TabularRmdp& model, const std::vector<bool>& observed,
             const AbstractionSettings& settings, int repetitions, bool verify_this = true) {
  Timing a, wall;
  for (int i = 0; i + 1 < repetitions; ++i) {
    const double c = cpu_seconds();
    const auto t = std::chrono::steady_clock::now();
    const Abstraction abs(model, observed, settings);
    a.add(cpu_seconds() - c);
    wall.add(seconds_since(t));
  }
  const double c = cpu_seconds();
  const auto t = std::chrono::steady_clock::now();
  const Abstraction abs(model, observed, settings);
  a.add(cpu_seconds() - c);
  wall.add(seconds_since(t));
  if (!verify || !verify_this) {
    report(what, abs, a.best, wall.best, nullptr, 0.0);
    return;
  }
  const double v = cpu_seconds();
  const PartitionReport r = verify_partition(abs);
  report(what, abs, a.best, wall.best, &r, cpu_seconds() - v);
}

// `door_actions`: every state also allows goToDoor(d) for its seen doors and one random door (drawn
// from a generator of its own, so that the states are those without door actions).
model::TabularRmdp synthetic(std::size_t n, std::uint64_t seed, bool door_actions = false) {
  auto v = std::make_shared<model::Vocabulary>();
  const auto object = v->add_type("object");
  const auto room = v->add_type("room", object), door = v->add_type("door", object);
  for (int i = 1; i <= 12; ++i) v->add_constant("r" + std::to_string(i), room);
  for (int i = 1; i <= 40; ++i) v->add_constant("d" + std::to_string(i), door);
  const auto in_room = v->add_predicate("inRoom", model::PredicateKind::state, {room});
  const auto see_door = v->add_predicate("seeDoor", model::PredicateKind::state, {door});
  const auto app = v->add_predicate("appGoal", model::PredicateKind::state, {object});
  const auto away = v->add_predicate("awayGoal", model::PredicateKind::state, {object});
  const auto between = v->add_predicate("between", model::PredicateKind::state, {door, door});
  const auto near = v->add_predicate("nearGoal", model::PredicateKind::state, {});
  v->add_predicate("stay", model::PredicateKind::action, {});
  const auto go_to_door = v->add_predicate("goToDoor", model::PredicateKind::action, {door});
  auto states = std::make_shared<model::HerbrandBase>(v, model::PredicateKind::state);
  auto actions = std::make_shared<model::HerbrandBase>(v, model::PredicateKind::action);
  model::TabularRmdpBuilder b(states, actions);
  const auto stay = b.add_action(actions->id({*v->find_predicate("stay"), {}}));
  std::vector<rmdp::ActionId> go_to(12 + 40, 0);
  if (door_actions)
    for (rmdp::ConstantId d = 12; d < 52; ++d)
      go_to[d] = b.add_action(actions->id({go_to_door, {d}}));
  Rng rng(seed), action_rng(derive_seed(seed, 7));
  std::set<std::vector<rmdp::AtomId>> seen;
  std::vector<rmdp::StateId> all;
  while (seen.size() < n) {
    std::vector<rmdp::AtomId> atoms;
    const rmdp::ConstantId r = static_cast<rmdp::ConstantId>(uniform_index(rng, 12));
    atoms.push_back(states->id({in_room, {r}}));
    if (uniform_index(rng, 2)) atoms.push_back(states->id({app, {r}}));
    const std::size_t k = 1 + uniform_index(rng, 6);
    std::vector<rmdp::ConstantId> doors;
    while (doors.size() < k) {
      const auto d = static_cast<rmdp::ConstantId>(12 + uniform_index(rng, 40));
      if (std::find(doors.begin(), doors.end(), d) == doors.end()) doors.push_back(d);
    }
    for (const auto d : doors) {
      atoms.push_back(states->id({see_door, {d}}));
      const std::size_t rel = uniform_index(rng, 3);
      if (rel == 1) atoms.push_back(states->id({app, {d}}));
      if (rel == 2) atoms.push_back(states->id({away, {d}}));
    }
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j)
        if (i != j && uniform_index(rng, 4) == 0)
          atoms.push_back(states->id({between, {doors[i], doors[j]}}));
    if (uniform_index(rng, 3) == 0) atoms.push_back(states->id({near, {}}));
    std::sort(atoms.begin(), atoms.end());
    if (!seen.insert(atoms).second) continue;
    const auto s = b.add_state(model::StateDescription(atoms));
    b.add_transition(s, stay, s, 1.0);
    if (door_actions) {
      const auto extra = static_cast<rmdp::ConstantId>(12 + uniform_index(action_rng, 40));
      if (std::find(doors.begin(), doors.end(), extra) == doors.end()) doors.push_back(extra);
      for (const auto d : doors) b.add_transition(s, go_to[d], s, 1.0);
    }
    all.push_back(s);
  }
  b.set_initial_uniform(all);
  return b.build();
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int grid = 317, repetitions = 3;
  std::size_t n_synthetic = 100000, n_plain = 20000;
  bool shipped = true;
  bool no_shipped = false, no_verify = false;
  CLI::App app{"rmdp abstraction benchmark: abstracting and verifying 10^5 ground states"};
  app.add_option("--grid", grid, "width of the generated grid domain (width^2 states; 0: skip)");
  app.add_option("--synthetic", n_synthetic, "states of the hard synthetic set (0: skip)");
  app.add_option("--synthetic-plain", n_plain,
                 "states of the synthetic set verified under plain substitution");
  app.add_option("--repetitions", repetitions, "repetitions; the fastest counts")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-shipped", no_shipped, "skip the shipped domains");
  app.add_flag("--no-verify", no_verify, "skip verification");
  CLI11_PARSE(app, argc, argv);
  shipped = !no_shipped;
  verify = !no_verify;
  try {
    AbstractionSettings variant, core, injective;
    core.semantics = Semantics::core;
    injective.substitution = Substitution::injective;
    if (grid > 0) {
      const auto t = std::chrono::steady_clock::now();
      const auto task = domain::compile(
          domain::check(dsl::parse_text(rmdp::bench::generated_domain(grid), "generated.rmdp")));
      std::printf("grid %d compiled in %.1f s (not part of the figures)\n", grid, seconds_since(t));
      measure("grid, variant/plain", task.model, task.observed, variant, repetitions);
      measure("grid, core", task.model, task.observed, core, repetitions);
      AbstractionSettings grid_linked;
      grid_linked.action_variables = ActionVariables::linked;
      measure("grid, linked", task.model, task.observed, grid_linked, repetitions, false);
    }
    if (n_synthetic > 0) {
      const model::TabularRmdp m = synthetic(n_synthetic, 1);
      measure("synthetic, variant/inj.", m, {}, injective, repetitions);
      if (n_plain > 0) {
        // Plain substitution: verification tests every quotient of every sigma (slower).
        const model::TabularRmdp small =
            n_plain == n_synthetic ? model::TabularRmdp(m) : synthetic(n_plain, 1);
        measure("synthetic, variant/plain", small, {}, variant, 1);
      }
      measure("synthetic, core", m, {}, core, repetitions);
      // Abstract actions: the same states with goToDoor actions, fresh and linked.
      const model::TabularRmdp md = synthetic(n_synthetic, 1, true);
      AbstractionSettings linked = injective, core_linked = core;
      linked.action_variables = core_linked.action_variables = ActionVariables::linked;
      measure("synth.+goTo, variant fresh", md, {}, injective, repetitions, false);
      measure("synth.+goTo, variant linked", md, {}, linked, repetitions, false);
      measure("synth.+goTo, core fresh", md, {}, core, repetitions, false);
      measure("synth.+goTo, core linked", md, {}, core_linked, repetitions, false);
    }
    if (shipped) {
      for (const char* name : {"blocksworld.rmdp", "keys_doors.rmdp"}) {
        const auto path = std::filesystem::path(RMDP_SOURCE_DIR) / "domains" / name;
        const auto task = domain::compile(domain::check(dsl::parse_file(path)));
        measure((std::string(name) + ", variant/plain").c_str(), task.model, task.observed, variant,
                repetitions);
        measure((std::string(name) + ", variant/inj.").c_str(), task.model, task.observed,
                injective, repetitions);
        measure((std::string(name) + ", core").c_str(), task.model, task.observed, core,
                repetitions);
        AbstractionSettings linked;
        linked.action_variables = ActionVariables::linked;
        measure((std::string(name) + ", linked").c_str(), task.model, task.observed, linked,
                repetitions, false);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
