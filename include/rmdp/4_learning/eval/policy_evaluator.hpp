#pragma once
// Exact V^pi by the method that suits the system: a sparse LU whose symbolic analysis is kept for
// the next solve with the same sparsity pattern, or a preconditioned Krylov solver checked against
// an error bound where the LU's fill-in makes it slow (large or densely connected models).

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <vector>

#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::eval {

/// A stochastic policy over a TabularRmdp: pi(a | s) for every allowed pair, indexed like the
/// model's pairs (pair_begin(s) + k is the k-th action of A^s). Goal and terminal states are
/// ignored.
using PairDistribution = std::vector<double>;

/// How PolicyEvaluator solves (I - gamma P_pi) V = R_pi.
enum class EvaluationMethod {
  /// sparse_lu up to EvaluationSettings::direct_limit states, iterative above; sparse_lu whatever
  /// the size when the system contracts too little for the iterative method's error bound (see
  /// iterative).
  automatic,
  /// Eigen's SparseLU (COLAMD ordering): exact up to rounding, the same numbers bit for bit as a
  /// fresh factorisation whether or not the symbolic analysis is reused.
  sparse_lu,
  /// BiCGSTAB with a diagonal (Jacobi) preconditioner, then Gauss-Seidel sweeps while the
  /// error bound is not met, then sparse_lu as the last resort. Needs room for the bound: with q
  /// as in EvaluationSettings::tolerance, tolerance * (1 - q) >= 1e-13 (a residual target well
  /// above the rounding of V; for tolerance 1e-9, q <= 0.9999), else sparse_lu solves it.
  iterative,
};

struct EvaluationSettings {
  EvaluationMethod method = EvaluationMethod::automatic;
  /// automatic: the largest number of states solved by sparse_lu. Below it the LU is exact, its
  /// analyses and answers are reused across a learner's evaluations, and small models keep the
  /// numbers they always had; a single fresh solve there is a few milliseconds either way
  /// (docs/performance.md, "Exact policy evaluation").
  std::size_t direct_limit = 2000;
  /// iterative: the accuracy contract. With q = gamma * max_s sum_s' P_pi(s, s') < 1 and the
  /// Bellman residual r = |R_pi + gamma P_pi V - V|_inf of the answer V, |V - V^pi|_inf <=
  /// r / (1 - q); the answer is returned only when r / (1 - q) <= tolerance * |V|_inf (up to the
  /// rounding of the residual's own evaluation, about 1e-16 of V's scale per term).
  double tolerance = 1e-9;
  /// iterative: at most this many Krylov iterations per attempt and Gauss-Seidel sweeps in all.
  std::size_t max_iterations = 10000;
  /// sparse_lu: how many sparsity patterns (with their symbolic analysis, factors and last
  /// answer) an evaluator keeps; the least recently used is dropped first. 0 keeps none.
  std::size_t cached_patterns = 4;
};

/// What the last PolicyEvaluator::evaluate did.
struct EvaluationReport {
  /// sparse_lu or iterative: the method that produced the answer (iterative falls back to
  /// sparse_lu when its bound cannot be met).
  EvaluationMethod method = EvaluationMethod::automatic;
  /// sparse_lu: the symbolic analysis of an earlier solve with the same pattern was reused.
  bool pattern_reused = false;
  /// sparse_lu: I - gamma P_pi and R_pi were those of an earlier solve bit for bit, whose answer
  /// was returned again.
  bool answer_reused = false;
  /// iterative: the guaranteed |V - V^pi|_inf (r / (1 - q)); 0 for sparse_lu.
  double error_bound = 0.0;
  /// iterative: Krylov iterations plus Gauss-Seidel sweeps.
  std::size_t iterations = 0;
};

/// Solves V^pi of Equation (1) (see evaluate_policy) and keeps what a later solve can reuse: the
/// symbolic analysis of a sparsity pattern of I - gamma P_pi (which depends only on which pairs
/// pi uses, so it repeats between evaluations of a learner's greedy policies), the numeric
/// factors and the answer. Reuse never changes a number: the answers are bit for bit those of a
/// fresh evaluator with the same settings. One evaluator is not safe to use from two threads at
/// once; it may serve any number of models (the cache is keyed by the matrix, not the model).
class PolicyEvaluator {
 public:
  /// Throws rmdp::SettingsError naming EvaluationSettings::tolerance when it is not positive.
  explicit PolicyEvaluator(EvaluationSettings settings = {});
  /// An evaluator bound to one model, which must outlive it and stay unchanged: evaluate(pi) then
  /// also remembers the last few policies (EvaluationSettings::cached_patterns of them) and
  /// answers a policy equal bit for bit to one of them without building its system.
  explicit PolicyEvaluator(const model::TabularRmdp& model, EvaluationSettings settings = {});
  ~PolicyEvaluator();
  PolicyEvaluator(PolicyEvaluator&&) noexcept;
  PolicyEvaluator& operator=(PolicyEvaluator&&) noexcept;

  /// V^pi per state, V = 0 in goal and terminal states. Throws rmdp::Error when pi is not a
  /// distribution over A^s (1e-9), when EvaluationSettings are invalid (tolerance not positive: a
  /// SettingsError) or when the system is singular.
  std::vector<double> evaluate(const model::TabularRmdp& model, const PairDistribution& pi);
  /// evaluate(model, pi) with the bound model (std::logic_error when none is bound).
  std::vector<double> evaluate(const PairDistribution& pi);

  const EvaluationSettings& settings() const { return settings_; }
  /// The bound model, or nullptr.
  const model::TabularRmdp* model() const { return model_; }
  const EvaluationReport& last_report() const { return report_; }

 private:
  struct Cache;
  const model::TabularRmdp* model_ = nullptr;
  EvaluationSettings settings_;
  EvaluationReport report_;
  std::unique_ptr<Cache> cache_;
};

/// The method `automatic` chooses for `model` under pi (sparse_lu or iterative), as described
/// there.
EvaluationMethod choose_method(const model::TabularRmdp& model, const PairDistribution& pi,
                               const EvaluationSettings& settings = {});

}  // namespace rmdp::eval
