#include "rmdp/4_learning/learn/eligibility_traces.hpp"

#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace rmdp::learn {

namespace detail {

#if defined(__linux__)
namespace {
constexpr std::size_t huge_page = std::size_t{2} << 20;
bool is_large(std::size_t bytes) {
  return bytes >= 2 * huge_page;
}
}  // namespace
#endif

void* allocate_table(std::size_t bytes) {
#if defined(__linux__)
  if (is_large(bytes)) {
    const std::size_t size = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = std::aligned_alloc(huge_page, size);
    if (p == nullptr) throw std::bad_alloc();
    madvise(p, size, MADV_HUGEPAGE);  // a hint: without huge pages the table is as before
    return p;
  }
#endif
  return ::operator new(bytes);
}

void free_table(void* p, std::size_t bytes) noexcept {
#if defined(__linux__)
  if (is_large(bytes)) {
    std::free(p);
    return;
  }
#endif
  ::operator delete(p);
}

}  // namespace detail

ReplacingTraces::ReplacingTraces(std::size_t num_entries, double decay, double cutoff)
    : decay_(decay), cutoff_(cutoff), last_visit_(num_entries, Time{0}) {
  if (num_entries >= std::numeric_limits<std::uint32_t>::max() - sink_slots)
    throw std::invalid_argument("ReplacingTraces: too many (state, action) pairs");
  if (!(decay >= 0.0 && decay <= 1.0))
    throw std::invalid_argument("ReplacingTraces: decay gamma*lambda = " + std::to_string(decay) +
                                " is not in [0, 1]");
  if (!(cutoff >= 0.0 && cutoff < 1.0))
    throw std::invalid_argument("ReplacingTraces: cut-off " + std::to_string(cutoff) +
                                " is not in [0, 1)");
  // powers_[k] = decay^k by repeated multiplication (as a full table would decay them), for the
  // ages k with decay^k >= cutoff; exact traces (cut-off 0 or decay 1) grow the table on demand.
  powers_.assign(1, 1.0);
  if (cutoff == 0.0 || decay == 1.0) {
    window_ = unbounded;
  } else {
    for (double next = decay; next >= cutoff; next *= decay) powers_.push_back(next);
    window_ = powers_.size();
  }
  sink_ = static_cast<std::uint32_t>(num_entries);
  buffer_limit_ = window_ == unbounded ? unbounded : first_slot + 2 * window_;
  buffer_.reserve(first_slot + (window_ == unbounded ? 1024 : 2 * window_));
  buffer_.resize(first_slot);  // the spare slot
}

void ReplacingTraces::clear() {
  active_from_ = time_;
  active_ = 0;
  buffer_start_ = time_;
  buffer_.resize(first_slot);  // the spare slot alone
}

void ReplacingTraces::drop_expired() {
  const std::size_t drop = buffer_.size() - first_slot - (window_ - 1);
  const auto first = buffer_.begin() + static_cast<std::ptrdiff_t>(first_slot);
  buffer_.erase(first, first + static_cast<std::ptrdiff_t>(drop));
  buffer_start_ += drop;
}

double ReplacingTraces::trace(std::size_t entry) const {
  const auto visited = static_cast<std::uint64_t>(last_visit_.at(entry));
  if (visited < active_from_) return 0.0;
  return powers_[static_cast<std::size_t>(time_ - 1 - visited)];
}

}  // namespace rmdp::learn
