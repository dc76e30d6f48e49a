#pragma once
// A cache-line prefetch for the models' and learners' hints (TabularRmdp::prefetch_steps,
// ReplacingTraces::prefetch, SarsaLambda's fetch of the next state's rows).

namespace rmdp {

/// Starts loading the cache line of p; no effect on any value. An asm statement on x86, because
/// GCC's dead-code elimination drops a __builtin_prefetch at -O2 (and, at -O3, one whose address
/// comes from a load).
inline void prefetch_line(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}

}  // namespace rmdp
