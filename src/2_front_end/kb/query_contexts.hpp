// What each query is, for the watchdog's report of a query that does not stop.
#pragma once

#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include "rmdp/2_front_end/kb/error.hpp"

namespace rmdp::kb::detail {

// Descriptions of prepared and state queries are built once, when they are
// created, and stay at a fixed index; ad-hoc queries and goal directives
// share slot 0, rewritten per call.  The Prolog thread only selects an
// index before a query (no allocation on the per-state path); the watchdog
// thread copies a description under the mutex, and only when it reports.
class QueryContexts {
 public:
  QueryContexts() { slots_.emplace_back(); }
  // A fixed description; returns its index.
  std::size_t add(std::string text, SourceLocation where) {
    std::lock_guard lock(mu_);
    slots_.push_back(Diagnostic{});
    slots_.back().message = std::move(text);
    slots_.back().where = std::move(where);
    return slots_.size() - 1;
  }
  void set_adhoc(std::string_view text, SourceLocation where) {
    std::lock_guard lock(mu_);
    slots_.front().message.assign(text);
    slots_.front().where = std::move(where);
    current = 0;
  }
  [[nodiscard]] Diagnostic copy(std::size_t index) const {
    std::lock_guard lock(mu_);
    return index < slots_.size() ? slots_[index] : Diagnostic{};
  }
  std::size_t current = 0;  // Prolog thread only: the context of the next arm()

 private:
  mutable std::mutex mu_;
  std::deque<Diagnostic> slots_;  // .message: the query text, .where: its location
};

}  // namespace rmdp::kb::detail
