// Prolog engines in parallel (kb::Engine::parallel): what a call of parallel() costs, what
// thread-local fluents cost against dynamic ones, and the cost of a state query per state with
// 1, 2 and 4 workers, as process CPU time (work added by running in parallel: locks, cache
// traffic) and wall time (the speed-up, which needs that many idle cores).
//
// The knowledge base is a graph of 2,000 nodes; a state is at(Node) and holding(Key), and the
// derived predicates follow one and two edges.

#include <time.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rmdp/2_front_end/kb/engine.hpp"

namespace {

using rmdp::kb::Engine;
using rmdp::kb::GroundAtom;
using rmdp::kb::StateQuery;

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void consult(Engine& e, const std::string& module, bool thread_local_fluents) {
  std::string kb;
  for (int i = 0; i < 2000; ++i)
    kb += "e(n" + std::to_string(i) + ", n" + std::to_string((i * 7 + 1) % 2000) + ").\n";
  kb +=
      "next(Y) :- at(X), e(X, Y).\nnext2(Z) :- at(X), e(X, Y), e(Y, Z).\n"
      "held(K) :- holding(K).\n";
  if (thread_local_fluents)
    e.declare_thread_local(module, {"at/1", "holding/1"});
  else
    e.declare_dynamic(module, {"at/1", "holding/1"});
  e.consult(module, kb, module + ".pl");
}

struct Cost {
  double cpu_us;
  double wall_us;
};

// Per state: `threads` workers share `states` round robin, each with its own StateQuery.
Cost per_state(Engine& e, const std::string& module, std::size_t threads,
               const std::vector<std::vector<GroundAtom>>& states) {
  const double c0 = cpu_seconds(), w0 = wall_seconds();
  e.parallel(threads, [&](std::size_t w) {
    StateQuery q = e.state_query(module, {"at/1", "holding/1"}, {"next/1", "next2/1", "held/1"});
    std::vector<GroundAtom> out;
    for (std::size_t i = w; i < states.size(); i += threads) q.evaluate(states[i], out);
  });
  const double n = static_cast<double>(states.size());
  return {(cpu_seconds() - c0) / n * 1e6, (wall_seconds() - w0) / n * 1e6};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kb::Engine::parallel: call overhead and cost per state by number of workers"};
  std::size_t n_states = 40000;
  int rounds = 3;
  app.add_option("--states", n_states, "states per measurement")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "interleaved rounds (best kept)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  Engine& e = Engine::instance();
  consult(e, "kb_local", true);
  consult(e, "kb_shared", false);
  std::vector<std::vector<GroundAtom>> states(n_states);
  for (std::size_t i = 0; i < n_states; ++i)
    states[i] = {{e.symbol("at"), {e.symbol("n" + std::to_string(i % 2000))}},
                 {e.symbol("holding"), {e.symbol("k" + std::to_string(i % 5))}}};

  e.parallel(4, [](std::size_t) {});  // the workers' engines are made on first use
  constexpr int kCalls = 200;
  double call_us = 1e300;
  const std::vector<std::size_t> thread_counts{1, 2, 4};
  std::vector<Cost> best(thread_counts.size(), Cost{1e300, 1e300});
  double dynamic_cpu = 1e300;
  for (int r = 0; r < rounds; ++r) {
    const double w0 = wall_seconds();
    for (int c = 0; c < kCalls; ++c) e.parallel(4, [](std::size_t) {});
    call_us = std::min(call_us, (wall_seconds() - w0) / kCalls * 1e6);
    dynamic_cpu = std::min(dynamic_cpu, per_state(e, "kb_shared", 1, states).cpu_us);
    for (std::size_t k = 0; k < thread_counts.size(); ++k) {
      const Cost c = per_state(e, "kb_local", thread_counts[k], states);
      best[k].cpu_us = std::min(best[k].cpu_us, c.cpu_us);
      best[k].wall_us = std::min(best[k].wall_us, c.wall_us);
    }
  }
  std::printf("parallel(4, empty body): %.1f us per call (wall)\n", call_us);
  std::printf("1 thread, dynamic fluents: %.2f us CPU per state\n", dynamic_cpu);
  for (std::size_t k = 0; k < thread_counts.size(); ++k)
    std::printf("%zu thread(s), thread-local fluents: %.2f us CPU, %.2f us wall per state\n",
                thread_counts[k], best[k].cpu_us, best[k].wall_us);
  return 0;
}
