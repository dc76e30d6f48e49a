#include "rmdp/4_learning/eval/policy_evaluator.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "policy_system.hpp"
#include "rmdp/0_base/base/error.hpp"

namespace rmdp::eval {
namespace {

using ColumnMatrix = Eigen::SparseMatrix<double>;
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Lu = Eigen::SparseLU<ColumnMatrix>;

constexpr double minimum_relative_residual = 1e-13;

template <typename T>
bool same_bits(const T* a, const T* b, Eigen::Index count) {
  return count == 0 || std::memcmp(a, b, static_cast<std::size_t>(count) * sizeof(T)) == 0;
}

bool same_pattern(const ColumnMatrix& a, const ColumnMatrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
         same_bits(a.outerIndexPtr(), b.outerIndexPtr(), a.outerSize() + 1) &&
         same_bits(a.innerIndexPtr(), b.innerIndexPtr(), a.nonZeros());
}

// Sparse LU with its analysis and last answer, for one sparsity pattern.
struct LuSlot {
  ColumnMatrix matrix;
  Eigen::VectorXd reward;
  Eigen::VectorXd answer;
  Lu lu;
  std::uint64_t used = 0;
};

void zero_terminal(const model::TabularRmdp& model, Eigen::VectorXd& v) {
  for (Eigen::Index s = 0; s < v.size(); ++s)
    if (model.is_terminal(static_cast<StateId>(s))) v[s] = 0.0;
}

Eigen::VectorXd lu_solve(Lu& lu, const Eigen::VectorXd& reward) {
  if (lu.info() != Eigen::Success)
    throw Error("policy evaluation: factorisation of I - gamma P_pi failed");
  Eigen::VectorXd v = lu.solve(reward);
  if (lu.info() != Eigen::Success) throw Error("policy evaluation: the linear solve failed");
  return v;
}

// |V - V^pi|_inf <= |R_pi - (I - gamma P_pi) V|_inf / (1 - q) for q < 1.
double error_bound(const RowMatrix& a, const Eigen::VectorXd& reward, const Eigen::VectorXd& v,
                   double contraction) {
  const double residual = (reward - a * v).lpNorm<Eigen::Infinity>();
  return residual / (1.0 - contraction);
}

// One Gauss-Seidel sweep V(s) <- (R(s) - sum_{s' != s} A(s,s') V(s')) / A(s,s).
void gauss_seidel_sweep(const RowMatrix& a, const Eigen::VectorXd& reward, Eigen::VectorXd& v) {
  for (Eigen::Index s = 0; s < a.outerSize(); ++s) {
    double sum = reward[s];
    double diagonal = 1.0;
    for (RowMatrix::InnerIterator it(a, s); it; ++it) {
      if (it.index() == s)
        diagonal = it.value();
      else
        sum -= it.value() * v[it.index()];
    }
    v[s] = sum / diagonal;
  }
}

}  // namespace

struct PolicyEvaluator::Cache {
  std::vector<std::unique_ptr<LuSlot>> slots;
  std::uint64_t clock = 0;
};

PolicyEvaluator::PolicyEvaluator(EvaluationSettings settings)
    : settings_(settings), cache_(std::make_unique<Cache>()) {
  if (!(settings_.tolerance > 0.0))
    throw Error("EvaluationSettings::tolerance must be positive, not " +
                std::to_string(settings_.tolerance));
}

PolicyEvaluator::~PolicyEvaluator() = default;
PolicyEvaluator::PolicyEvaluator(PolicyEvaluator&&) noexcept = default;
PolicyEvaluator& PolicyEvaluator::operator=(PolicyEvaluator&&) noexcept = default;

namespace {

EvaluationMethod method_for(const detail::PolicySystem& system,
                            const EvaluationSettings& settings) {
  const auto n = static_cast<std::size_t>(system.matrix.rows());
  // The iterative answer must reach a residual of tolerance * (1 - q) * |V|: at least ~500 ulps.
  if (!(settings.tolerance * (1.0 - system.contraction) >= minimum_relative_residual))
    return EvaluationMethod::sparse_lu;
  switch (settings.method) {
    case EvaluationMethod::sparse_lu:
      return EvaluationMethod::sparse_lu;
    case EvaluationMethod::iterative:
      return EvaluationMethod::iterative;
    case EvaluationMethod::automatic:
      break;
  }
  return n <= settings.direct_limit ? EvaluationMethod::sparse_lu : EvaluationMethod::iterative;
}

// BiCGSTAB (Jacobi) attempts with a tightening tolerance, then Gauss-Seidel sweeps, until the bound
// holds; false when it never does.
bool solve_iteratively(const detail::PolicySystem& system, const model::TabularRmdp& model,
                       const EvaluationSettings& settings, Eigen::VectorXd& v,
                       EvaluationReport& report) {
  const RowMatrix& a = system.matrix;
  const double slack = 1.0 - system.contraction;
  const auto met = [&] {
    zero_terminal(model, v);
    report.error_bound = error_bound(a, system.reward, v, system.contraction);
    return report.error_bound <= settings.tolerance * v.lpNorm<Eigen::Infinity>();
  };
  Eigen::BiCGSTAB<RowMatrix, Eigen::DiagonalPreconditioner<double>> krylov;
  krylov.setMaxIterations(static_cast<Eigen::Index>(settings.max_iterations));
  krylov.compute(a);
  v = Eigen::VectorXd::Zero(a.rows());
  if (krylov.info() == Eigen::Success) {
    // Eigen's tolerance bounds |R - A V|_2 / |R|_2; the contract needs the sup norm over (1 - q).
    double tolerance = settings.tolerance * slack;
    for (int attempt = 0; attempt < 3; ++attempt, tolerance *= 1e-2) {
      krylov.setTolerance(tolerance);
      Eigen::VectorXd next = krylov.solveWithGuess(system.reward, v);
      report.iterations += static_cast<std::size_t>(krylov.iterations());
      if (!next.allFinite()) break;
      v.swap(next);
      if (met()) return true;
    }
  }
  if (!v.allFinite()) v.setZero();
  for (std::size_t sweep = 0; sweep < settings.max_iterations; ++sweep) {
    gauss_seidel_sweep(a, system.reward, v);
    ++report.iterations;
    if (sweep % 8 == 7 && met()) return true;
  }
  return met();
}

}  // namespace

EvaluationMethod choose_method(const model::TabularRmdp& model, const PairDistribution& pi,
                               const EvaluationSettings& settings) {
  return method_for(detail::policy_system(model, pi), settings);
}

std::vector<double> PolicyEvaluator::evaluate(const model::TabularRmdp& model,
                                              const PairDistribution& pi) {
  report_ = EvaluationReport{};
  const detail::PolicySystem system = detail::policy_system(model, pi);
  Eigen::VectorXd v;
  if (method_for(system, settings_) == EvaluationMethod::iterative) {
    report_.method = EvaluationMethod::iterative;
    if (solve_iteratively(system, model, settings_, v, report_))
      return std::vector<double>(v.data(), v.data() + v.size());
    report_ = EvaluationReport{};
  }
  report_.method = EvaluationMethod::sparse_lu;
  const ColumnMatrix matrix = system.matrix;
  if (settings_.cached_patterns == 0) {
    Lu lu;
    lu.compute(matrix);
    v = lu_solve(lu, system.reward);
    zero_terminal(model, v);
    return std::vector<double>(v.data(), v.data() + v.size());
  }
  Cache& cache = *cache_;
  LuSlot* slot = nullptr;
  for (auto& candidate : cache.slots)
    if (same_pattern(candidate->matrix, matrix)) slot = candidate.get();
  if (slot) {
    report_.pattern_reused = true;
    const ColumnMatrix& old = slot->matrix;
    if (same_bits(old.valuePtr(), matrix.valuePtr(), old.nonZeros()) &&
        slot->reward.size() == system.reward.size() &&
        same_bits(slot->reward.data(), system.reward.data(), system.reward.size())) {
      report_.answer_reused = true;
      slot->used = ++cache.clock;
      return std::vector<double>(slot->answer.data(), slot->answer.data() + slot->answer.size());
    }
  } else {
    if (cache.slots.size() < settings_.cached_patterns) {
      cache.slots.push_back(std::make_unique<LuSlot>());
      slot = cache.slots.back().get();
    } else {
      slot = cache.slots.front().get();
      for (auto& candidate : cache.slots)
        if (candidate->used < slot->used) slot = candidate.get();
    }
    slot->answer.resize(0);
    slot->lu.analyzePattern(matrix);
  }
  slot->used = ++cache.clock;
  slot->matrix = matrix;
  slot->reward.resize(0);  // not a valid answer key until the solve succeeds
  slot->lu.factorize(slot->matrix);
  v = lu_solve(slot->lu, system.reward);
  zero_terminal(model, v);
  slot->reward = system.reward;
  slot->answer = v;
  return std::vector<double>(v.data(), v.data() + v.size());
}

}  // namespace rmdp::eval
