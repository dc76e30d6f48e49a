#pragma once
// Partition verification: S_sigma computed from the semantics of Section 3 itself, by grounding
// sigma (groundings.hpp), and checked against the abstraction map.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction {

/// How verify_partition computes S_sigma.
enum class VerifyMethod {
  /// enumerate when the substitutions of all sigmas total at most max_enumerated_substitutions
  /// (variant semantics), structural otherwise.
  automatic,
  /// Literally Section 3: every substitution theta of every sigma, sigma·theta looked up among the
  /// described states. Exponential in the number of variables; variant semantics only.
  enumerate,
  /// The same sets without enumerating constants. A plain substitution is a merging of variables
  /// (a quotient of sigma) followed by an injective one, and sigma·theta = description(s) for an
  /// injective theta exactly when the abstraction of s is isomorphic to sigma. So: each state is
  /// tested against its sigma (isomorphism; core semantics: theta-equivalence), the sigmas are
  /// tested pairwise within buckets of invariants, and under plain substitution every quotient of
  /// every sigma is tested against the sigmas. Isomorphism and theta-equivalence are decided by a
  /// backtracking homomorphism search, independent of the canonical labelling that built the map.
  structural,
};

const char* to_string(VerifyMethod method);

/// Options of verify_partition.
struct VerifyOptions {
  VerifyMethod method = VerifyMethod::automatic;
  std::size_t max_enumerated_substitutions = 2'000'000;
  /// Structural, plain substitution: a sigma with more quotients (products of Bell numbers of its
  /// variables per type) is matched against every candidate state instead.
  std::size_t max_quotients = 100'000;
};

/// A state of S in several S_sigma.
struct Overlap {
  StateId state = 0;
  std::vector<AbstractStateId> sigmas;  ///< increasing
};

/// The verdict of verify_partition and its evidence.
struct PartitionReport {
  Semantics semantics = Semantics::variant;
  Substitution substitution = Substitution::plain;
  /// S_sigma per sigma of the abstraction, from the semantics (not from the map), increasing.
  std::vector<std::vector<StateId>> members;
  std::vector<StateId> uncovered;                 ///< in no S_sigma
  std::vector<Overlap> overlaps;                  ///< in two or more S_sigma
  std::vector<StateId> misassigned;               ///< in exactly one S_sigma, not the map's sigma
  std::vector<AbstractStateId> empty;             ///< sigmas with S_sigma empty
  std::vector<AbstractStateId> not_cores;         ///< core semantics: sigmas that are not cores
  VerifyMethod method = VerifyMethod::enumerate;  ///< the method used: enumerate or structural
  std::size_t substitutions = 0;                  ///< enumerate: substitutions enumerated
  std::size_t groundings_outside = 0;  ///< enumerate: groundings that are not states of S
  std::size_t tests = 0;               ///< structural: isomorphism / equivalence tests
  std::size_t quotients = 0;           ///< structural: quotients of sigmas tested
  std::size_t matched_sigmas = 0;      ///< structural: sigmas matched against candidate states
  /// The smallest counterexample (fewest atoms, then lowest state id; overlaps and uncovered
  /// states first), printed with its sigmas and substitutions; empty when the partition holds.
  std::string counterexample;

  bool covers() const { return uncovered.empty(); }
  bool disjoint() const { return overlaps.empty(); }
  bool non_empty() const { return empty.empty(); }
  bool agrees_with_map() const { return misassigned.empty(); }
  bool is_partition() const {
    return covers() && disjoint() && non_empty() && agrees_with_map() && not_cores.empty();
  }
};

/// Computes S_sigma for every sigma of `abstraction` from its semantics and substitution kind
/// (settings()) and checks that the S_sigma cover S, are pairwise disjoint, are non-empty and agree
/// with the abstraction map. Under variant semantics and injective substitution, and under core
/// semantics, the partition holds by construction; under the paper's plain substitution an
/// abstract state with two atoms of one predicate also grounds to states with one.
PartitionReport verify_partition(const Abstraction& abstraction, const VerifyOptions& options = {});

/// A human-readable verdict: totals, then `partition: yes`, or `partition: NO` and the counts and
/// the counterexample.
std::string describe(const PartitionReport& report, const Abstraction& abstraction);

}  // namespace rmdp::abstraction
