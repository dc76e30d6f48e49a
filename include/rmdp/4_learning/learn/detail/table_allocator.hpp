#pragma once
// Storage of a learner's large per-(s, a) tables (the trace times of ReplacingTraces).

#include <cstddef>

namespace rmdp::learn::detail {

/// Memory for a table of `bytes` bytes: from 4 MiB on (on Linux), aligned to 2 MiB and advised to
/// the kernel as huge-page memory (madvise MADV_HUGEPAGE) before anything touches it, so that
/// random access across it needs far fewer TLB entries; a hint the kernel may ignore. Smaller
/// tables: operator new. Throws std::bad_alloc.
void* allocate_table(std::size_t bytes);
/// Frees what allocate_table(bytes) returned.
void free_table(void* p, std::size_t bytes) noexcept;

/// A std::allocator-like allocator over allocate_table.
template <class T>
struct TableAllocator {
  using value_type = T;
  TableAllocator() = default;
  template <class U>
  TableAllocator(const TableAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_table(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { free_table(p, n * sizeof(T)); }
  friend bool operator==(const TableAllocator&, const TableAllocator&) { return true; }
};

}  // namespace rmdp::learn::detail
