#pragma once
// The Q table of a QFunction as an Eigen matrix, for programs that compute with it (norms,
// comparisons, exports). Apart from q_function.hpp so that the learners' headers need no Eigen.

#include <Eigen/Core>

#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::learn {

/// A Q table as an Eigen matrix: one row per state, one column per action.
using QTable = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// q as a |S| x |A| matrix (a view of its storage, valid while q lives; the trace sinks are not
/// part of it).
inline Eigen::Map<const QTable> matrix(const QFunction& q) {
  return {q.data(), static_cast<Eigen::Index>(q.num_states()),
          static_cast<Eigen::Index>(q.num_actions())};
}
inline Eigen::Map<QTable> matrix(QFunction& q) {
  return {q.data(), static_cast<Eigen::Index>(q.num_states()),
          static_cast<Eigen::Index>(q.num_actions())};
}

}  // namespace rmdp::learn
