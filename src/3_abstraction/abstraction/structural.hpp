#pragma once
// The structural method of partition verification: S_sigma without enumerating constants, by
// isomorphism and theta-equivalence tests (VerifyMethod::structural). Not installed.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "homomorphism.hpp"
#include "membership.hpp"
#include "pattern.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/verification.hpp"

namespace rmdp::abstraction::detail {

/// Computes S_sigma for every sigma of an abstraction, counting its tests into a report.
class Structural {
 public:
  Structural(const Abstraction& abs, StateIndex& index, PartitionReport& report)
      : abs_(abs), index_(index), r_(report), v_(abs.vocabulary()) {}

  /// S_sigma per sigma of `sigmas` (the abstraction's, as patterns), increasing. Under core
  /// semantics also fills the report's not_cores.
  std::vector<std::vector<StateId>> run(const std::vector<Pattern>& sigmas,
                                        const VerifyOptions& options);

 private:
  using Buckets = KeyMap<std::vector<AbstractStateId>>;

  bool isomorphic(const Pattern& a, const Pattern& b);
  bool equivalent(const Pattern& a, const Pattern& b);
  bool is_core(const Pattern& p);
  std::vector<std::vector<StateId>> direct_members(const std::vector<Pattern>& sigmas);
  std::vector<std::vector<AbstractStateId>> same_sigmas(const std::vector<Pattern>& sigmas);
  void add_quotient_members(const std::vector<Pattern>& sigmas, const VerifyOptions& options,
                            std::vector<std::vector<StateId>>& members);
  static std::size_t quotient_count(const Pattern& p);
  template <class F>
  void for_each_quotient(const Pattern& p, F&& f);

  const Abstraction& abs_;
  StateIndex& index_;
  PartitionReport& r_;
  const model::Vocabulary& v_;
  HomSearch hom_;
  std::vector<std::uint32_t> map_;
  bool core_ = false;
  // Per sigma its bucket key (weak under core semantics, else strong); sigmas by bucket key.
  std::vector<std::vector<std::uint32_t>> skey_;
  Buckets strong_, weak_;
};

}  // namespace rmdp::abstraction::detail
