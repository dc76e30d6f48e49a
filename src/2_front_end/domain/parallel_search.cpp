#include "parallel_search.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

namespace rmdp::domain {
namespace {

// States per call into Prolog: enough to spread the call's cost, few enough to keep a batch's
// answers small and every thread busy (a short queue is shared out, see take). 256 rather than
// 64 took 1.5-3 % less CPU on the grid benchmark, on one thread and on two.
constexpr std::size_t batch_size = 256;
// Batches taken and not yet committed, per thread: the window in which threads may run ahead
// of the commits.
constexpr std::size_t batches_per_thread = 4;
// A batch costs about 50 us besides its states (the call into Prolog and waking a thread: on the
// grid benchmark, whose queue stays short, sharing it out in ever smaller batches took 17 % more
// CPU on two threads than on one). While other batches are out, which will queue more states, a
// worker waits for enough queued states to take about this long to expand, at the cost per state
// measured so far, up to half a full batch: cheap states go in large batches, and states that
// take milliseconds are still shared out one by one.
constexpr double min_batch_seconds = 1e-3;
constexpr std::size_t max_min_batch = batch_size / 2;

}  // namespace

ParallelSearch::ParallelSearch(StateSpace& space, std::size_t threads,
                               std::function<void()> committed,
                               std::function<void()> between_batches)
    : space_(space),
      threads_(std::max<std::size_t>(threads, 1)),
      committed_(std::move(committed)),
      between_batches_(std::move(between_batches)) {}

std::size_t ParallelSearch::run(
    kb::Engine& engine,
    const std::function<std::unique_ptr<StateExpander>(std::size_t worker)>& expander) {
  engine.parallel(threads_, [&](std::size_t worker) {
    try {
      const std::unique_ptr<StateExpander> mine = expander(worker);
      work(worker, *mine);
      const std::lock_guard<std::mutex> guard(mutex_);
      constraint_checks_ += mine->constraint_checks();
    } catch (...) {
      const std::lock_guard<std::mutex> guard(mutex_);
      stop_ = true;
      changed_.notify_all();
      throw;
    }
  });
  return constraint_checks_;
}

// Worker 0 commits the oldest batch as soon as it is expanded, and ends the search when no state
// is left; every worker expands batches while the window has room.
void ParallelSearch::work(std::size_t worker, StateExpander& expander) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (worker == 0 && !batches_.empty() && batches_.begin()->second.expanded) {
      commit_front();
      if (between_batches_) {
        lock.unlock();
        between_batches_();  // an exception ends the search: run() stops the other workers
        lock.lock();
      }
      continue;
    }
    if (worker == 0 && batches_.empty() && !space_.has_queued()) {
      stop_ = true;
      changed_.notify_all();
      return;
    }
    std::size_t sequence = 0;
    if (!take(sequence)) {
      changed_.wait(lock);
      continue;
    }
    Batch& batch = batches_.at(sequence);  // map nodes stay put while others are added
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    expander.expand(batch.fluents, batch.expansions);
    const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - start;
    lock.lock();
    const double per_state = spent.count() / static_cast<double>(batch.states.size());
    seconds_per_state_ =
        seconds_per_state_ == 0.0 ? per_state : 0.75 * seconds_per_state_ + 0.25 * per_state;
    batch.expanded = true;
    changed_.notify_all();
  }
}

// The next queued states as a batch, if the window has room: about an equal share of the queue
// for each thread while it is short, but not fewer states than min_batch() while other batches
// are out. Which states a batch holds changes no result: batches are committed in queue order.
bool ParallelSearch::take(std::size_t& sequence) {
  if (!space_.has_queued() || batches_.size() >= batches_per_thread * threads_) return false;
  const std::size_t queued = space_.size() - handed_out_;
  const std::size_t least = std::min(queued, min_batch());
  if (queued < min_batch() && !batches_.empty()) return false;
  const std::size_t n = std::clamp<std::size_t>((queued + threads_ - 1) / threads_,
                                                std::max<std::size_t>(least, 1), batch_size);
  sequence = taken_++;
  Batch& batch = batches_[sequence];
  if (!spare_.empty()) {
    batch = std::move(spare_.back());
    spare_.pop_back();
  }
  batch.states.clear();
  batch.atoms.clear();
  batch.fluents.clear();
  batch.expanded = false;
  while (batch.states.size() < n && space_.has_queued()) {
    batch.states.push_back(space_.next_queued());
    const Fluents f = space_.fluents(batch.states.back());
    batch.atoms.insert(batch.atoms.end(), f.begin(), f.end());
  }
  const AtomId* at = batch.atoms.data();
  for (const std::size_t s : batch.states) {
    const std::size_t size = space_.fluents(s).size();
    batch.fluents.emplace_back(at, size);
    at += size;
  }
  handed_out_ += batch.states.size();
  return true;
}

// The fewest states worth a batch of their own while other batches are out (min_batch_seconds).
std::size_t ParallelSearch::min_batch() const {
  if (seconds_per_state_ == 0.0) return 1;
  const double states = min_batch_seconds / seconds_per_state_;
  return states >= static_cast<double>(max_min_batch)
             ? max_min_batch
             : std::max<std::size_t>(1, static_cast<std::size_t>(states));
}

// Commits the oldest batch; a state's error ends the search.
void ParallelSearch::commit_front() {
  auto front = batches_.begin();
  Batch& batch = front->second;
  try {
    for (std::size_t i = 0; i < batch.expansions.size(); ++i) {
      commit(space_, batch.states[i], batch.expansions[i]);
      committed_();
    }
  } catch (...) {
    stop_ = true;
    changed_.notify_all();
    throw;
  }
  spare_.push_back(std::move(batch));
  batches_.erase(front);
  changed_.notify_all();
}

}  // namespace rmdp::domain
