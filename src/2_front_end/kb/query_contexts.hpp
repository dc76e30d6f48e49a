// What each query is, for the watchdog's report of a query that does not stop.
#pragma once

#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rmdp/2_front_end/kb/error.hpp"

namespace rmdp::kb::detail {

// Descriptions of prepared and state queries are built once, when they are
// created, and stay at a fixed index; ad-hoc queries and goal directives
// use one slot per Prolog thread, rewritten per call.  A Prolog thread only
// selects an index before a query (no allocation on the per-state path);
// the watchdog thread copies a description under the mutex, and only when
// it reports.
class QueryContexts {
 public:
  QueryContexts() { slots_.emplace_back(); }  // slot 0: the ad-hoc slot of the main thread
  // A fixed description; returns its index.
  std::size_t add(std::string text, SourceLocation where) {
    std::lock_guard lock(mu_);
    slots_.push_back(Diagnostic{});
    slots_.back().message = std::move(text);
    slots_.back().where = std::move(where);
    return slots_.size() - 1;
  }
  // An ad-hoc slot for a worker thread, reused once released.
  std::size_t acquire_adhoc() {
    std::lock_guard lock(mu_);
    if (!free_.empty()) {
      const std::size_t i = free_.back();
      free_.pop_back();
      return i;
    }
    slots_.emplace_back();
    return slots_.size() - 1;
  }
  void release_adhoc(std::size_t index) {
    std::lock_guard lock(mu_);
    free_.push_back(index);
  }
  void set(std::size_t index, std::string_view text, SourceLocation where) {
    std::lock_guard lock(mu_);
    slots_[index].message.assign(text);
    slots_[index].where = std::move(where);
  }
  [[nodiscard]] Diagnostic copy(std::size_t index) const {
    std::lock_guard lock(mu_);
    return index < slots_.size() ? slots_[index] : Diagnostic{};
  }

 private:
  mutable std::mutex mu_;
  std::deque<Diagnostic> slots_;  // .message: the query text, .where: its location
  std::vector<std::size_t> free_;
};

}  // namespace rmdp::kb::detail
