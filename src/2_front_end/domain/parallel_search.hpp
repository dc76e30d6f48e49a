#pragma once
// The breadth-first search of a compilation on several threads: workers take batches of queued
// states in queue order, expand them at once (each with a Prolog engine and a StateExpander of
// its own), and the calling thread commits the expansions in the order the batches were taken.
// The state space, its numbering and the first error are then those of a sequential search,
// whatever the number of threads and however the threads are scheduled.

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "rmdp/2_front_end/kb/engine.hpp"
#include "state_expansion.hpp"
#include "state_space.hpp"

namespace rmdp::domain {

class ParallelSearch {
 public:
  /// `committed` runs on the calling thread after each state is committed (the memory budget and
  /// progress); `between_batches` (may be empty) after each batch is committed, without the
  /// search's lock, so that a slow call holds up no worker (a stop request; it may read what only
  /// the commits change: the states found, the transitions). An exception either throws ends the
  /// search.
  ParallelSearch(StateSpace& space, std::size_t threads, std::function<void()> committed,
                 std::function<void()> between_batches = {});

  /// Expands every queued state and every state found, until none is left. `expander(worker)`
  /// makes the expander of a worker on the worker's thread (worker 0: the calling thread), where
  /// it lives until the worker ends. Throws the error of the first state, in queue order, whose
  /// expansion raised one (or what `committed` throws); returns the constraint checks made.
  std::size_t run(
      kb::Engine& engine,
      const std::function<std::unique_ptr<StateExpander>(std::size_t worker)>& expander);

 private:
  // The states' fluents are copied: the state space's move as it grows. A committed batch is
  // kept for a later one, which reuses the memory of its arrays.
  struct Batch {
    std::vector<std::size_t> states;
    std::vector<AtomId> atoms;
    std::vector<Fluents> fluents;  // of states[i], in atoms
    std::vector<Expansion> expansions;
    bool expanded = false;
  };

  void work(std::size_t worker, StateExpander& expander);
  bool take(std::size_t& sequence);
  std::size_t min_batch() const;
  void commit_front();

  StateSpace& space_;
  std::size_t threads_;
  std::function<void()> committed_;
  std::function<void()> between_batches_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::size_t, Batch> batches_;  // taken and not yet committed, by sequence number
  std::vector<Batch> spare_;              // committed, for reuse
  std::size_t taken_ = 0;                 // batches taken so far
  std::size_t handed_out_ = 0;            // states taken so far
  bool stop_ = false;
  std::size_t constraint_checks_ = 0;
  double seconds_per_state_ = 0.0;  // of expanding, a moving average over the batches
};

}  // namespace rmdp::domain
