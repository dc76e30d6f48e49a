// rmdp::kb state queries: fast assert/derive/retract cycles over a state's fluents.
#pragma once

#include <cstddef>
#include <exception>
#include <memory>
#include <span>
#include <vector>

#include "rmdp/2_front_end/kb/options.hpp"
#include "rmdp/2_front_end/kb/symbol.hpp"
#include "rmdp/2_front_end/kb/value.hpp"

namespace rmdp::kb {

class Engine;
namespace detail {
struct StateQueryState;  // the recorded fluents and derived goals (src/2_front_end/kb)
}  // namespace detail

// The answers of one state in a batch (StateQuery::evaluate over several states).
struct StateAnswers {
  std::vector<GroundAtom> atoms;  // flat ground atoms, sorted, no duplicates
  std::vector<Value> terms;       // the other results
};

// Made by Engine::state_query; bound to the engine and to the thread that made it.  Its
// fluents should be thread-local (Engine::declare_thread_local) when it is used in parallel.
class StateQuery {
 public:
  StateQuery(StateQuery&&) noexcept;
  StateQuery& operator=(StateQuery&&) noexcept;
  StateQuery(const StateQuery&) = delete;
  StateQuery& operator=(const StateQuery&) = delete;
  ~StateQuery();

  // Assert `state` (atoms of the declared fluents), collect every solution
  // of the derived predicates (sorted, duplicates removed), retract all
  // fluent clauses.  Results must be flat ground atoms.
  std::vector<GroundAtom> evaluate(std::span<const GroundAtom> state,
                                   const QueryOptions& opts = {});
  void evaluate(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                const QueryOptions& opts = {});
  // As above, but results that are not flat ground atoms (terms carrying numbers or lists, e.g.
  // computed outcomes) are returned as Values in `terms` instead of raising an error.
  void evaluate(std::span<const GroundAtom> state, std::vector<GroundAtom>& atoms,
                std::vector<Value>& terms, const QueryOptions& opts = {});
  // Several states in one call into Prolog, in order: state i is atoms[ends[i-1], ends[i])
  // (from 0 for i = 0), and out[i] holds what evaluate(state, atoms, terms) gives for it. The
  // time limit applies to each state. When state i raises an error, `out` holds the answers of
  // the states before it (out.size() == i) and the error is thrown.
  void evaluate(std::span<const GroundAtom> atoms, std::span<const std::size_t> ends,
                std::vector<StateAnswers>& out, const QueryOptions& opts = {});

 private:
  friend class Engine;
  explicit StateQuery(std::unique_ptr<detail::StateQueryState> state);
  void evaluate_into(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                     std::vector<Value>* terms, const QueryOptions& opts);
  // The batch's call: the index of the state that raised `error`, else ends.size().
  std::size_t evaluate_batch(std::span<const GroundAtom> atoms, std::span<const std::size_t> ends,
                             std::vector<StateAnswers>& out, const QueryOptions& opts,
                             std::exception_ptr& error);
  std::unique_ptr<detail::StateQueryState> state_;
};

}  // namespace rmdp::kb
