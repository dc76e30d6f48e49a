// The shipped relational domains (domains/*.rmdp): each is compiled through the DSL and Prolog and
// compared, state by state and transition by transition, with a model of the same dynamics built
// here in plain C++ (no Prolog). Then: a deliberately broken variant is caught by an integrity
// constraint, and Sarsa(lambda) learns a greedy policy within 2% of V*.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/eval/value_iteration.hpp"
#include "rmdp/4_learning/learn/greedy_policy.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
namespace fs = std::filesystem;
using rmdp::test::atom_text;
using rmdp::test::read_text;

namespace {

const fs::path source_dir{RMDP_SOURCE_DIR};

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

/// `text` with the one occurrence of `from` replaced by `to` (fails the test when `from` is not
/// there exactly once, so that a variant cannot silently stop being broken).
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(from, at + 1) == std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

/// A scratch copy of the repository layout (domains/, kb/) under the temporary directory, removed
/// at the end of the test.
class ScratchTree {
 public:
  ScratchTree() {
    static int counter = 0;
    root_ = fs::temp_directory_path() /
            ("rmdp-test-domains-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  ScratchTree(const ScratchTree&) = delete;
  ScratchTree& operator=(const ScratchTree&) = delete;
  ~ScratchTree() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  /// Writes `text` at root/relative and returns the full path.
  fs::path write(const std::string& relative, const std::string& text) const {
    write_text(root_ / relative, text);
    return root_ / relative;
  }
  /// Copies the repository's file `relative` to the same place in the scratch tree.
  void copy(const std::string& relative) const {
    write(relative, read_text(source_dir / relative));
  }

 private:
  fs::path root_;
};

/// A state as the sorted, space-separated list of its fluent atoms (derived atoms left out).
using StateKey = std::string;

StateKey make_key(std::vector<std::string> atoms) {
  std::sort(atoms.begin(), atoms.end());
  std::string key;
  for (const auto& a : atoms) {
    if (!key.empty()) key += ' ';
    key += a;
  }
  return key;
}

StateKey compiled_key(const model::TabularRmdp& model, rmdp::StateId s,
                      const std::set<std::string>& fluents) {
  std::vector<std::string> atoms;
  for (const rmdp::AtomId id : model.state_description(s).atoms()) {
    const model::Atom atom = model.state_atoms().atom(id);
    if (fluents.count(model.vocabulary().predicate(atom.predicate).name) != 0)
      atoms.push_back(atom_text(model.vocabulary(), atom));
  }
  return make_key(std::move(atoms));
}

std::string compiled_action(const model::TabularRmdp& model, rmdp::ActionId a) {
  return atom_text(model.vocabulary(), model.action_atoms().atom(model.action_description(a)));
}

/// The reference model built in C++: the states reachable from b0 by breadth-first search, each
/// with its goal flag, entry reward, and per allowed ground action the distribution of successors.
struct ReferenceModel {
  std::vector<StateKey> states;
  std::map<StateKey, std::size_t> index;
  std::vector<bool> goal;
  std::vector<double> reward;
  std::vector<std::map<std::string, std::map<std::size_t, double>>> actions;
  std::map<std::size_t, double> initial;
  double discount = 0.95;
};

/// Breadth-first search over a C++ simulator `Dynamics` with
///   StateKey key(const S&); bool goal(const S&); double reward(const S&);
///   std::vector<std::pair<std::string, std::vector<std::pair<S, double>>>> actions(const S&);
template <typename S, typename Dynamics>
ReferenceModel explore(const Dynamics& dynamics, const std::vector<std::pair<S, double>>& initial,
                       double discount) {
  ReferenceModel m;
  m.discount = discount;
  std::deque<S> queue;
  const auto visit = [&](const S& s) {
    const StateKey key = dynamics.key(s);
    const auto [it, fresh] = m.index.emplace(key, m.states.size());
    if (fresh) {
      m.states.push_back(key);
      m.goal.push_back(dynamics.goal(s));
      m.reward.push_back(dynamics.reward(s));
      m.actions.emplace_back();
      queue.push_back(s);
    }
    return it->second;
  };
  for (const auto& [s, p] : initial) m.initial[visit(s)] += p;
  while (!queue.empty()) {
    const S s = queue.front();
    queue.pop_front();
    const std::size_t i = m.index.at(dynamics.key(s));
    if (m.goal[i]) continue;  // absorbing: the episode ends on entry
    for (const auto& [name, outcomes] : dynamics.actions(s)) {
      std::map<std::size_t, double> next;
      for (const auto& [t, p] : outcomes) next[visit(t)] += p;
      m.actions[i].emplace(name, std::move(next));
    }
  }
  return m;
}

/// V*(b0) of the reference model by plain value iteration (R paid on entry, V = 0 in goals).
double reference_optimal_value(const ReferenceModel& m) {
  std::vector<double> v(m.states.size(), 0.0);
  for (int iteration = 0; iteration < 100000; ++iteration) {
    double change = 0.0;
    for (std::size_t s = 0; s < v.size(); ++s) {
      if (m.goal[s]) continue;
      double best = -1e300;
      for (const auto& [name, next] : m.actions[s]) {
        double q = 0.0;
        for (const auto& [t, p] : next) q += p * (m.reward[t] + m.discount * v[t]);
        best = std::max(best, q);
      }
      change = std::max(change, std::abs(best - v[s]));
      v[s] = best;
    }
    if (change < 1e-14) break;
  }
  double value = 0.0;
  for (const auto& [s, p] : m.initial) value += p * v[s];
  return value;
}

/// The compiled model equals the reference: same states (a bijection on fluent sets), goals,
/// rewards, allowed actions, transition probabilities, b0, gamma; and the same V*.
void check_against_reference(const model::TabularRmdp& model, const ReferenceModel& ref,
                             const std::set<std::string>& fluents) {
  REQUIRE(model.num_states() == ref.states.size());
  std::vector<std::size_t> to_ref(model.num_states());
  std::set<std::size_t> seen;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    const StateKey key = compiled_key(model, s, fluents);
    INFO("compiled state " << s << ": " << model.state_name(s));
    const auto it = ref.index.find(key);
    REQUIRE(it != ref.index.end());
    REQUIRE(seen.insert(it->second).second);
    to_ref[s] = it->second;
  }
  CHECK(model.discount() == Approx(ref.discount));

  const auto b0 = model.initial_distribution();
  std::size_t mismatches = 0;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s) {
    const std::size_t r = to_ref[s];
    INFO("state " << ref.states[r]);
    CHECK(model.is_goal(s) == ref.goal[r]);
    CHECK(model.state_reward(s) == Approx(ref.reward[r]).margin(1e-12));
    const auto init = ref.initial.find(r);
    CHECK(b0[s] == Approx(init == ref.initial.end() ? 0.0 : init->second).margin(1e-12));
    if (ref.goal[r]) continue;

    std::set<std::string> compiled_names, reference_names;
    for (const auto& [name, next] : ref.actions[r]) reference_names.insert(name);
    const auto allowed = model.allowed_actions(s);
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      const std::string name = compiled_action(model, allowed[k]);
      compiled_names.insert(name);
      const auto expected = ref.actions[r].find(name);
      if (expected == ref.actions[r].end()) continue;  // reported by the name sets below
      std::map<std::size_t, double> got;
      for (const model::Outcome& o : model.outcomes(model.pair_begin(s) + k)) {
        got[to_ref[o.state]] += o.probability;
        CHECK(o.reward == Approx(ref.reward[to_ref[o.state]]).margin(1e-12));
      }
      bool same = got.size() == expected->second.size();
      for (const auto& [t, p] : expected->second) {
        const auto g = got.find(t);
        same = same && g != got.end() && std::abs(g->second - p) < 1e-9;
      }
      if (!same) {
        ++mismatches;
        std::ostringstream text;
        for (const auto& [t, p] : got) text << "  " << p << " -> " << ref.states[t] << '\n';
        text << "expected\n";
        for (const auto& [t, p] : expected->second)
          text << "  " << p << " -> " << ref.states[t] << '\n';
        INFO("action " << name << " has outcomes\n" << text.str());
        CHECK(same);
      }
    }
    CHECK(compiled_names == reference_names);
  }
  CHECK(mismatches == 0);

  const double v_star = eval::initial_value(model, eval::value_iteration(model).values);
  CHECK(v_star == Approx(reference_optimal_value(ref)).margin(1e-9));
}

domain::CompiledTask compile_file(const fs::path& path, const domain::TaskAssignment& task = {}) {
  const domain::Domain d = domain::load_domain(path.string());
  return domain::compile(d, task);
}

/// What compiling `path` threw: DomainError's what(), bare message and location (all empty when
/// it compiles).
struct CompileFailure {
  std::string what;
  std::string message;
  domain::SourceLocation location;
};

CompileFailure compile_error(const fs::path& path) {
  try {
    compile_file(path);
  } catch (const domain::DomainError& e) {
    return {e.what(), e.message(), e.location()};
  }
  return {};
}

/// The atoms of the state a constraint message names ("... in the reachable state p(a) ∧ q").
std::vector<std::string> state_in_message(const std::string& message) {
  const std::string marker = "state ";
  const auto at = message.rfind(marker);
  if (at == std::string::npos) return {};
  std::vector<std::string> atoms;
  std::string rest = message.substr(at + marker.size());
  const std::string conjunction = " \u2227 ";
  for (std::size_t from = 0;;) {
    const auto next = rest.find(conjunction, from);
    atoms.push_back(rest.substr(from, next == std::string::npos ? std::string::npos : next - from));
    if (next == std::string::npos) break;
    from = next + conjunction.size();
  }
  return atoms;
}

/// 1-based line of the first occurrence of `needle` in `text`.
std::size_t line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<std::size_t>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

/// Sarsa(lambda) with GLIE-style schedules (epsilon and mu decay linearly over the run) and an
/// optimistic Q_0 = 1 (the largest return), as in tests/4_learning/eval/test_learning.cpp. Returns
/// V^pi(b0) of the greedy policy of the learnt Q, evaluated exactly.
double learn_greedy_value(const model::TabularRmdp& model, std::uint64_t seed, int episodes) {
  learn::SarsaLambdaParameters parameters;
  parameters.discount = model.discount();
  parameters.initial_q = 1.0;
  learn::SarsaLambda sarsa(model.num_states(), model.num_actions(), parameters);
  model::TabularEnvironment env(model, derive_seed(seed, 0));
  Rng rng(derive_seed(seed, 1));
  for (int k = 0; k < episodes; ++k) {
    const double remaining = 1.0 - static_cast<double>(k) / episodes;
    sarsa.set_epsilon(0.2 * remaining);
    sarsa.set_learning_rate(0.05 * remaining + 0.001);
    sarsa.run_episode(env, rng);
  }
  const auto pi = eval::pair_distribution(model, learn::GreedyPolicy(sarsa.q()));
  return eval::initial_value(model, eval::evaluate_policy(model, pi));
}

// ------------------------------------------------------------------------------ blocks world

/// A blocks-world configuration: on[b] for the blocks a, b, c, d (0..3); 4 is the table.
using Blocks = std::array<int, 4>;
constexpr int table = 4;
const char* const block_names[] = {"a", "b", "c", "d", "table"};

bool legal(const Blocks& on) {
  for (int b = 0; b < 4; ++b) {
    if (on[b] == b) return false;
    for (int other = 0; other < b; ++other)
      if (on[b] != table && on[b] == on[other]) return false;
    int x = b, steps = 0;  // following on[] must reach the table within four steps
    while (x != table && steps++ <= 4) x = on[x];
    if (x != table) return false;
  }
  return true;
}

bool clear(const Blocks& on, int place) {
  return place == table || std::none_of(on.begin(), on.end(), [&](int p) { return p == place; });
}

/// The tower bottom..top given as block indices, e.g. {3, 2, 1, 0} = a on b on c on d on table.
struct BlocksDynamics {
  std::array<int, 4> tower;  // bottom first

  bool goal(const Blocks& on) const {
    int below = table;
    for (const int b : tower) {
      if (on[b] != below) return false;
      below = b;
    }
    return true;
  }
  double reward(const Blocks& on) const { return goal(on) ? 1.0 : 0.0; }
  StateKey key(const Blocks& on) const {
    std::vector<std::string> atoms;
    for (int b = 0; b < 4; ++b)
      atoms.push_back(std::string("on(") + block_names[b] + "," + block_names[on[b]] + ")");
    return make_key(std::move(atoms));
  }
  std::vector<std::pair<std::string, std::vector<std::pair<Blocks, double>>>> actions(
      const Blocks& on) const {
    std::vector<std::pair<std::string, std::vector<std::pair<Blocks, double>>>> out;
    for (int b = 0; b < 4; ++b) {
      if (!clear(on, b)) continue;
      for (int to = 0; to <= table; ++to) {
        if (to == b || to == on[b] || !clear(on, to)) continue;
        Blocks moved = on;
        moved[b] = to;
        out.push_back({std::string("move(") + block_names[b] + "," + block_names[to] + ")",
                       {{moved, 0.9}, {on, 0.1}}});
      }
    }
    return out;
  }
};

std::vector<Blocks> all_legal_configurations() {
  std::vector<Blocks> out;
  for (int code = 0; code < 5 * 5 * 5 * 5; ++code) {
    Blocks on{code % 5, code / 5 % 5, code / 25 % 5, code / 125};
    if (legal(on)) out.push_back(on);
  }
  return out;
}

ReferenceModel blocks_reference(const BlocksDynamics& dynamics) {
  std::vector<Blocks> starts;
  for (const Blocks& on : all_legal_configurations())
    if (!dynamics.goal(on)) starts.push_back(on);
  std::vector<std::pair<Blocks, double>> initial;
  for (const Blocks& on : starts)
    initial.emplace_back(on, 1.0 / static_cast<double>(starts.size()));
  return explore<Blocks>(dynamics, initial, 0.95);
}

const std::set<std::string> blocks_fluents{"on"};
const fs::path blocksworld_path = source_dir / "domains" / "blocksworld.rmdp";

// ------------------------------------------------------------------------------ keys and doors

/// Position (row 1..3, column 1..4), keys held, doors open.
struct KeysDoors {
  int row = 1, column = 1;
  std::array<bool, 2> has{};
  std::array<bool, 2> open{};
};

/// The map of keys_doors.facts, written again independently:
///   row 1:  c11 c12 | c13 | c14       k2 on c13
///   row 2:  c21 c22 d1 c23 | c24      d1 joins c22-c23, opened by k1
///   row 3:  c31 c32 | c33 d2 c34      d2 joins c33-c34, opened by k2; k1 on c31
struct KeysDoorsDynamics {
  int goal_row = 1, goal_column = 4;

  static std::string cell(int row, int column) {
    return "c" + std::to_string(row) + std::to_string(column);
  }

  /// The door (0 = d1, 1 = d2) on the passage from (r, c) eastwards, -1 for none, -2 for a wall.
  static int east_passage(int r, int c) {
    if (c == 4) return -2;
    if (c == 2) return r == 2 ? 0 : -2;
    if (c == 3) return r == 3 ? 1 : -2;
    return -1;
  }
  /// The cell one step in direction d (0 north, 1 south, 2 east, 3 west), if free.
  static bool step(const KeysDoors& s, int d, int& row, int& column) {
    row = s.row + (d == 1) - (d == 0);
    column = s.column + (d == 2) - (d == 3);
    if (row < 1 || row > 3 || column < 1 || column > 4) return false;
    if (d >= 2) {
      const int door = east_passage(s.row, std::min(column, s.column));
      if (door == -2) return false;
      if (door >= 0 && !s.open[door]) return false;
    }
    return true;
  }

  bool goal(const KeysDoors& s) const { return s.row == goal_row && s.column == goal_column; }
  double reward(const KeysDoors& s) const { return goal(s) ? 1.0 : 0.0; }
  StateKey key(const KeysDoors& s) const {
    std::vector<std::string> atoms{"at(" + cell(s.row, s.column) + ")"};
    for (int k = 0; k < 2; ++k) {
      if (s.has[k]) atoms.push_back("has(k" + std::to_string(k + 1) + ")");
      if (s.open[k]) atoms.push_back("open(d" + std::to_string(k + 1) + ")");
    }
    return make_key(std::move(atoms));
  }
  std::vector<std::pair<std::string, std::vector<std::pair<KeysDoors, double>>>> actions(
      const KeysDoors& s) const {
    static const char* const directions[] = {"north", "south", "east", "west"};
    std::vector<std::pair<std::string, std::vector<std::pair<KeysDoors, double>>>> out;
    for (int d = 0; d < 4; ++d) {
      int r = 0, c = 0;
      if (!step(s, d, r, c)) continue;
      std::vector<std::pair<KeysDoors, double>> next;
      const int sides[2] = {d < 2 ? 2 : 0, d < 2 ? 3 : 1};
      for (const auto& [direction, p] :
           {std::pair{d, 0.8}, std::pair{sides[0], 0.1}, std::pair{sides[1], 0.1}}) {
        KeysDoors t = s;
        if (step(s, direction, r, c)) {
          t.row = r;
          t.column = c;
        }
        next.emplace_back(t, p);
      }
      out.push_back({std::string("move(") + directions[d] + ")", next});
    }
    const int key_row[2] = {3, 1}, key_column[2] = {1, 3};
    for (int k = 0; k < 2; ++k) {
      if (s.has[k] || s.row != key_row[k] || s.column != key_column[k]) continue;
      KeysDoors t = s;
      t.has[k] = true;
      out.push_back({"pickup(k" + std::to_string(k + 1) + ")", {{t, 1.0}}});
    }
    // door k is next to the cells (row, column) and (row, column + 1); key k opens door k
    const int door_row[2] = {2, 3}, door_column[2] = {2, 3};
    for (int k = 0; k < 2; ++k) {
      const bool next_to =
          s.row == door_row[k] && (s.column == door_column[k] || s.column == door_column[k] + 1);
      if (!next_to || s.open[k] || !s.has[k]) continue;
      KeysDoors t = s;
      t.open[k] = true;
      out.push_back({"unlock(d" + std::to_string(k + 1) + ")", {{t, 1.0}}});
    }
    return out;
  }
};

ReferenceModel keys_doors_reference(const KeysDoorsDynamics& dynamics) {
  return explore<KeysDoors>(dynamics, {{KeysDoors{}, 1.0}}, 0.95);
}

const std::set<std::string> keys_doors_fluents{"at", "has", "open"};
const fs::path keys_doors_path = source_dir / "domains" / "keys_doors.rmdp";

}  // namespace

// ============================================================================== blocks world

TEST_CASE("the independent blocks-world enumeration counts the configurations of four blocks",
          "[domains][blocksworld]") {
  // Configurations of n labelled blocks = sets of ordered stacks = sum_k Lah(n, k),
  // Lah(n, k) = C(n-1, k-1) n! / k!: for n = 4, 24 + 36 + 12 + 1 = 73.
  const auto factorial = [](int n) {
    int f = 1;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
  };
  const auto choose = [&](int n, int k) {
    return factorial(n) / (factorial(k) * factorial(n - k));
  };
  int lah_sum = 0;
  for (int k = 1; k <= 4; ++k) lah_sum += choose(3, k - 1) * factorial(4) / factorial(k);
  CHECK(lah_sum == 73);
  CHECK(all_legal_configurations().size() == 73);
  const ReferenceModel ref = blocks_reference(BlocksDynamics{{3, 2, 1, 0}});
  CHECK(ref.states.size() == 73);  // every configuration reachable (the goal included)
  CHECK(ref.initial.size() == 72);
}

TEST_CASE("blocksworld.rmdp compiles to the independently computed model",
          "[domains][blocksworld]") {
  const domain::CompiledTask task = compile_file(blocksworld_path);
  const model::TabularRmdp& model = task.model;
  INFO("compiled " << task.statistics.states << " states, " << task.statistics.pairs << " pairs, "
                   << task.statistics.transitions << " transitions in " << task.statistics.seconds
                   << " s");
  CHECK(task.domain_name == "blocksworld");
  CHECK(task.statistics.seconds > 0.0);  // reported; not asserted on (machines differ)
  CHECK(task.statistics.states == model.num_states());
  CHECK(model.num_states() == 73);
  CHECK(model.horizon() == 100);
  CHECK(model.discount() == Approx(0.95));

  const ReferenceModel ref = blocks_reference(BlocksDynamics{{3, 2, 1, 0}});
  REQUIRE(ref.states.size() == 73);
  check_against_reference(model, ref, blocks_fluents);

  // exactly one goal: the tower a on b on c on d on table
  std::vector<std::string> goals;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s)
    if (model.is_goal(s)) goals.push_back(compiled_key(model, s, blocks_fluents));
  CHECK(goals == std::vector<std::string>{"on(a,b) on(b,c) on(c,d) on(d,table)"});
}

TEST_CASE("blocksworld.rmdp builds the tower named by the task parameters",
          "[domains][blocksworld]") {
  // bottom = a, ..., top = d: the reverse tower; by symmetry V* is the same.
  const domain::TaskAssignment reverse{
      {"bottom", "a"}, {"lower", "b"}, {"upper", "c"}, {"top", "d"}};
  const domain::CompiledTask task = compile_file(blocksworld_path, reverse);
  const ReferenceModel ref = blocks_reference(BlocksDynamics{{0, 1, 2, 3}});
  check_against_reference(task.model, ref, blocks_fluents);
  std::map<std::string, std::string> effective(task.parameters.begin(), task.parameters.end());
  CHECK(effective == std::map<std::string, std::string>{
                         {"bottom", "a"}, {"lower", "b"}, {"upper", "c"}, {"top", "d"}});

  const domain::CompiledTask default_task = compile_file(blocksworld_path);
  const auto v = [](const model::TabularRmdp& m) {
    return eval::initial_value(m, eval::value_iteration(m).values);
  };
  CHECK(v(task.model) == Approx(v(default_task.model)).margin(1e-9));

  CHECK_THROWS_WITH(compile_file(blocksworld_path, {{"middle", "a"}}),
                    Catch::Matchers::Contains("no task parameter 'middle'"));
}

TEST_CASE("a blocks-world move that forgets to delete on(B, From) violates a constraint",
          "[domains][blocksworld]") {
  ScratchTree tree;
  tree.copy("kb/blocksworld.pl");
  const std::string broken =
      replace_once(read_text(blocksworld_path), "outcome 0.9 { add on(B, To); del on(B, From); }",
                   "outcome 0.9 { add on(B, To); }");
  const fs::path path = tree.write("domains/blocksworld.rmdp", broken);
  const CompileFailure failure = compile_error(path);
  INFO(failure.what);
  CHECK_THAT(failure.message, Catch::Matchers::Contains("'block_on_one_place'"));
  // reported at the constraint, in the broken file
  CHECK(failure.location.file == path.string());
  CHECK(failure.location.line == line_of(broken, "constraint block_on_one_place"));
  // the message names the offending state: some block on two places at once
  const std::vector<std::string> state = state_in_message(failure.message);
  std::map<std::string, int> places;
  for (const std::string& atom : state)
    if (atom.rfind("on(", 0) == 0) ++places[atom.substr(3, atom.find(',') - 3)];
  CHECK(state.size() == 5);
  CHECK(places.size() == 4);
  CHECK(std::any_of(places.begin(), places.end(), [](const auto& p) { return p.second == 2; }));

  // the shipped domain itself passes every constraint in every reachable state
  CHECK(compile_error(blocksworld_path).what.empty());
}

TEST_CASE("Sarsa(lambda) learns a blocks-world policy within 2% of V*",
          "[domains][blocksworld][learning]") {
  const std::uint64_t seed = 20261;
  INFO("seed " << seed);
  const domain::CompiledTask task = compile_file(blocksworld_path);
  const model::TabularRmdp& model = task.model;
  const double v_star = eval::initial_value(model, eval::value_iteration(model).values);
  // 3000 episodes: over seeds 1000..1199 the worst ratio V^pi / V* was 0.986.
  const double v = learn_greedy_value(model, seed, 3000);
  INFO("V^pi = " << v << ", V* = " << v_star << ", ratio " << v / v_star);
  CHECK(v >= 0.98 * v_star);
  CHECK(v <= v_star + 1e-9);
}

// ============================================================================== keys and doors

TEST_CASE("the independent keys-and-doors search counts the reachable states",
          "[domains][keys_doors]") {
  // no key: 6 cells left of d1; k1: 6; k1 + d1 open: 9 (columns 1-3); + k2: 9; + d2 open: 12.
  CHECK(keys_doors_reference(KeysDoorsDynamics{}).states.size() == 6 + 6 + 9 + 9 + 12);
  // with the goal on c24 the episode ends before c14 can be entered
  CHECK(keys_doors_reference(KeysDoorsDynamics{2, 4}).states.size() == 6 + 6 + 9 + 9 + 11);
}

TEST_CASE("keys_doors.rmdp compiles to the independently computed model", "[domains][keys_doors]") {
  const domain::CompiledTask task = compile_file(keys_doors_path);
  const model::TabularRmdp& model = task.model;
  INFO("compiled " << task.statistics.states << " states, " << task.statistics.pairs << " pairs, "
                   << task.statistics.transitions << " transitions in " << task.statistics.seconds
                   << " s");
  CHECK(task.domain_name == "keys_doors");
  CHECK(task.statistics.seconds > 0.0);  // reported; not asserted on
  CHECK(model.num_states() == 42);
  CHECK(model.horizon() == 100);
  check_against_reference(model, keys_doors_reference(KeysDoorsDynamics{}), keys_doors_fluents);

  std::vector<std::string> goals;
  for (rmdp::StateId s = 0; s < model.num_states(); ++s)
    if (model.is_goal(s)) goals.push_back(compiled_key(model, s, keys_doors_fluents));
  CHECK(goals == std::vector<std::string>{"at(c14) has(k1) has(k2) open(d1) open(d2)"});
}

TEST_CASE("keys_doors.rmdp takes the goal cell from the task", "[domains][keys_doors]") {
  const domain::CompiledTask task = compile_file(keys_doors_path, {{"goal", "c24"}});
  CHECK(task.model.num_states() == 41);
  check_against_reference(task.model, keys_doors_reference(KeysDoorsDynamics{2, 4}),
                          keys_doors_fluents);
  CHECK_THROWS_WITH(compile_file(keys_doors_path, {{"goal", "k1"}}),  // not a cell
                    Catch::Matchers::Contains("is not a constant of type 'cell'"));
}

TEST_CASE("unlocking a door without its key violates a constraint", "[domains][keys_doors]") {
  ScratchTree tree;
  tree.copy("kb/keys_doors.pl");
  tree.copy("domains/keys_doors.facts");
  const std::string broken =
      replace_once(read_text(keys_doors_path),
                   "pre {| next_to_door(Door), \\+ open(Door), opens(Key, Door), has(Key) |};",
                   "pre {| next_to_door(Door), \\+ open(Door) |};");
  const fs::path path = tree.write("domains/keys_doors.rmdp", broken);
  const CompileFailure failure = compile_error(path);
  INFO(failure.what);
  CHECK_THAT(failure.message, Catch::Matchers::Contains("'door_opened_without_key'"));
  CHECK(failure.location.file == path.string());
  CHECK(failure.location.line == line_of(broken, "constraint door_opened_without_key"));
  // the state: next to d1 (c22 or c23), d1 open, k1 not held
  const std::vector<std::string> state = state_in_message(failure.message);
  const std::set<std::string> atoms(state.begin(), state.end());
  CHECK(atoms.count("open(d1)") == 1);
  CHECK(atoms.count("has(k1)") == 0);
  CHECK(atoms.count("at(c22)") + atoms.count("at(c23)") == 1);

  CHECK(compile_error(keys_doors_path).what.empty());
}

TEST_CASE("Sarsa(lambda) learns a keys-and-doors policy within 2% of V*",
          "[domains][keys_doors][learning]") {
  const std::uint64_t seed = 20262;
  INFO("seed " << seed);
  const domain::CompiledTask task = compile_file(keys_doors_path);
  const model::TabularRmdp& model = task.model;
  const double v_star = eval::initial_value(model, eval::value_iteration(model).values);
  // 6000 episodes: over seeds 1000..1199 the worst ratio V^pi / V* was 0.993 (0.987 with 3000).
  const double v = learn_greedy_value(model, seed, 6000);
  INFO("V^pi = " << v << ", V* = " << v_star << ", ratio " << v / v_star);
  CHECK(v >= 0.98 * v_star);
  CHECK(v <= v_star + 1e-9);
}
