#include "parallel_search.hpp"

#include <algorithm>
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

}  // namespace

ParallelSearch::ParallelSearch(StateSpace& space, std::size_t threads,
                               std::function<void()> committed)
    : space_(space),
      threads_(std::max<std::size_t>(threads, 1)),
      committed_(std::move(committed)) {}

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
    expander.expand(batch.fluents, batch.expansions);
    lock.lock();
    batch.expanded = true;
    changed_.notify_all();
  }
}

// The next queued states as a batch, if the window has room: about an equal share of the queue
// for each thread while it is short.
bool ParallelSearch::take(std::size_t& sequence) {
  if (!space_.has_queued() || batches_.size() >= batches_per_thread * threads_) return false;
  const std::size_t queued = space_.size() - handed_out_;
  const std::size_t n = std::clamp<std::size_t>((queued + threads_ - 1) / threads_, 1, batch_size);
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
