#pragma once
// Tasks, learned policies and file helpers shared by the transfer tests.

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "rmdp/1_model/model/tabular_environment.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/3_abstraction/abstraction/abstract_environment.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/learn/sarsa_lambda.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"
#include "support/domain_text.hpp"

namespace rmdp::test {

inline domain::CompiledTask compile_shipped(const std::string& name,
                                            const domain::TaskAssignment& task = {}) {
  return domain::compile(
      domain::check(dsl::parse_file(std::filesystem::path(RMDP_SOURCE_DIR) / "domains" / name)),
      task);
}

inline domain::CompiledTask compile_corridor(const domain::TaskAssignment& task = {}) {
  return domain::compile(domain::check(dsl::parse_text(corridor_domain(), "corridor.rmdp")), task);
}

/// Q_ab learned by Sarsa(lambda) over the abstract environment (the active abstraction of Algorithm
/// 2).
inline learn::QFunction learn_q_ab(const domain::CompiledTask& task,
                                   const abstraction::Abstraction& abs, int episodes,
                                   std::uint64_t seed) {
  model::TabularEnvironment concrete(task.model);
  abstraction::AbstractEnvironment env(abs, concrete, seed);
  env.reset(seed);
  learn::SarsaLambda sarsa(env.num_states(), env.num_actions());
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) sarsa.run_episode(env, rng);
  return sarsa.q();
}

/// A fresh, empty folder of its own for each test.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rmdp-test-transfer-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// Writes `text` with every `from` replaced by `to` to `file`; requires at least one `from`.
inline void write_replaced(const std::filesystem::path& file, std::string text,
                           const std::string& from, const std::string& to) {
  std::size_t at = 0, n = 0;
  while ((at = text.find(from, at)) != std::string::npos) {
    text.replace(at, from.size(), to);
    at += to.size();
    ++n;
  }
  REQUIRE(n > 0);
  write_text(file, text);
}

/// argmax over abstract_actions(sigma) of Q_ab, computed here independently of the library.
inline std::vector<abstraction::AbstractActionId> expected_greedy(
    const abstraction::Abstraction& abs, const learn::QFunction& q,
    abstraction::AbstractStateId sigma) {
  std::vector<abstraction::AbstractActionId> out;
  double best = -std::numeric_limits<double>::infinity();
  for (const abstraction::AbstractActionId alpha : abs.abstract_actions(sigma))
    best = std::max(best, q(sigma, alpha));
  for (const abstraction::AbstractActionId alpha : abs.abstract_actions(sigma))
    if (q(sigma, alpha) == best) out.push_back(alpha);
  return out;
}

inline std::vector<abstraction::AbstractActionId> to_vector(
    std::span<const abstraction::AbstractActionId> s) {
  return {s.begin(), s.end()};
}

/// Expects `f` to throw PolicyFileError whose message names `file` and contains `reason`.
template <class F>
void require_policy_error(F&& f, const std::filesystem::path& file, const std::string& reason) {
  try {
    f();
    FAIL("no PolicyFileError; expected: " << reason);
  } catch (const transfer::PolicyFileError& e) {
    INFO(e.what());
    CHECK(e.file() == file);
    CHECK(std::string(e.what()).find("\"" + file.string() + "\"") != std::string::npos);
    CHECK(e.reason().find(reason) != std::string::npos);
    const Error& base = e;  // the one type a command line catches
    CHECK(std::string(base.what()).find(reason) != std::string::npos);
  }
}

/// A keys-and-doors task and the policy learned on it, shared by several tests.
struct KeysDoorsSource {
  explicit KeysDoorsSource(const std::string& goal)
      : task(compile_shipped("keys_doors.rmdp", {{"goal", goal}})),
        abs(abstraction::abstract_task(task)),
        q(learn_q_ab(task, abs, 150, 11)),
        record(transfer::make_policy_record(abs, q, task.domain_name, task.parameters)) {}
  domain::CompiledTask task;
  abstraction::Abstraction abs;  // refers to task.model: never copied or moved
  learn::QFunction q;
  transfer::AbstractPolicyRecord record;
};

/// Goal c14, beyond both doors.
inline const KeysDoorsSource& keys_doors_source() {
  static const KeysDoorsSource source("c14");
  return source;
}

}  // namespace rmdp::test
