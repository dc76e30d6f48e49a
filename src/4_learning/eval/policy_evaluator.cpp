#include "rmdp/4_learning/eval/policy_evaluator.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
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

// Sparse LU with its analysis and last answer, for one sparsity pattern (kept row-major as built,
// the form a new system is compared in).
struct LuSlot {
  std::vector<int> outer;
  std::vector<int> inner;
  std::vector<double> values;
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

// A policy of the bound model and its answer.
struct Memo {
  PairDistribution pi;
  std::vector<double> answer;
  std::uint64_t used = 0;
};

struct PolicyEvaluator::Cache {
  detail::PolicySystem system;
  std::vector<Memo> memos;
  std::vector<std::unique_ptr<LuSlot>> slots;
  std::uint64_t clock = 0;
};

PolicyEvaluator::PolicyEvaluator(EvaluationSettings settings)
    : settings_(settings), cache_(std::make_unique<Cache>()) {
  if (!(settings_.tolerance > 0.0))
    throw SettingsError("EvaluationSettings::tolerance",
                        "must be positive, got " + std::to_string(settings_.tolerance));
}

PolicyEvaluator::PolicyEvaluator(const model::TabularRmdp& model, EvaluationSettings settings)
    : PolicyEvaluator(settings) {
  model_ = &model;
}

PolicyEvaluator::~PolicyEvaluator() = default;
PolicyEvaluator::PolicyEvaluator(PolicyEvaluator&&) noexcept = default;
PolicyEvaluator& PolicyEvaluator::operator=(PolicyEvaluator&&) noexcept = default;

namespace {

EvaluationMethod method_for(const detail::PolicySystem& system,
                            const EvaluationSettings& settings) {
  const auto n = static_cast<std::size_t>(system.size());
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
  const RowMatrix a = system.view();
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
  detail::PolicySystem system;
  detail::build_policy_system(model, pi, system);
  return method_for(system, settings);
}

std::vector<double> PolicyEvaluator::evaluate(const model::TabularRmdp& model,
                                              const PairDistribution& pi) {
  report_ = EvaluationReport{};
  Cache& cache = *cache_;
  detail::PolicySystem& system = cache.system;
  detail::build_policy_system(model, pi, system);
  Eigen::VectorXd v;
  if (method_for(system, settings_) == EvaluationMethod::iterative) {
    report_.method = EvaluationMethod::iterative;
    if (solve_iteratively(system, model, settings_, v, report_))
      return std::vector<double>(v.data(), v.data() + v.size());
    report_ = EvaluationReport{};
  }
  report_.method = EvaluationMethod::sparse_lu;
  if (settings_.cached_patterns == 0) {
    Lu lu;
    lu.compute(ColumnMatrix(system.view()));
    v = lu_solve(lu, system.reward);
    zero_terminal(model, v);
    return std::vector<double>(v.data(), v.data() + v.size());
  }
  LuSlot* slot = nullptr;
  for (auto& candidate : cache.slots)
    if (candidate->outer == system.outer && candidate->inner == system.inner)
      slot = candidate.get();
  if (slot) {
    report_.pattern_reused = true;
    if (same_bits(slot->values.data(), system.values.data(),
                  static_cast<Eigen::Index>(system.values.size())) &&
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
    slot->outer = system.outer;
    slot->inner = system.inner;
    slot->matrix = system.view();
    slot->lu.analyzePattern(slot->matrix);
  }
  slot->used = ++cache.clock;
  slot->values = system.values;
  slot->reward.resize(0);  // not a valid answer key until the solve succeeds
  slot->matrix = system.view();
  slot->lu.factorize(slot->matrix);
  v = lu_solve(slot->lu, system.reward);
  zero_terminal(model, v);
  slot->reward = system.reward;
  slot->answer = v;
  return std::vector<double>(v.data(), v.data() + v.size());
}

std::vector<double> PolicyEvaluator::evaluate(const PairDistribution& pi) {
  if (!model_) throw std::logic_error("PolicyEvaluator::evaluate(pi): no model is bound");
  Cache& cache = *cache_;
  for (Memo& memo : cache.memos)
    if (memo.pi.size() == pi.size() &&
        same_bits(memo.pi.data(), pi.data(), static_cast<Eigen::Index>(pi.size()))) {
      report_ = EvaluationReport{};
      report_.method = EvaluationMethod::sparse_lu;
      report_.pattern_reused = report_.answer_reused = true;
      memo.used = ++cache.clock;
      return memo.answer;
    }
  std::vector<double> answer = evaluate(*model_, pi);
  // Only LU answers are remembered: an iterative solve is large, and not worth a copy of pi.
  if (report_.method != EvaluationMethod::sparse_lu || settings_.cached_patterns == 0)
    return answer;
  Memo* memo = nullptr;
  if (cache.memos.size() < settings_.cached_patterns) {
    memo = &cache.memos.emplace_back();
  } else {
    memo = &cache.memos.front();
    for (Memo& candidate : cache.memos)
      if (candidate.used < memo->used) memo = &candidate;
  }
  memo->pi = pi;
  memo->answer = answer;
  memo->used = ++cache.clock;
  return answer;
}

}  // namespace rmdp::eval
