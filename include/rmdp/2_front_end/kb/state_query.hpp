// rmdp::kb state queries: fast assert/derive/retract cycles over a state's fluents.
#pragma once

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

 private:
  friend class Engine;
  explicit StateQuery(std::unique_ptr<detail::StateQueryState> state);
  void evaluate_into(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                     std::vector<Value>* terms, const QueryOptions& opts);
  std::unique_ptr<detail::StateQueryState> state_;
};

}  // namespace rmdp::kb
