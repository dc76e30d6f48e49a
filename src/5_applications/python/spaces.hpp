#pragma once
// rmdp.Discrete, the action and observation spaces of the environments.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>

#include "rmdp/0_base/base/random.hpp"

namespace rmdp::python {

/// The space {start, ..., start + n - 1}, as Gymnasium's spaces.Discrete.
class Discrete {
 public:
  /// Throws ValueError when n < 1.
  explicit Discrete(std::int64_t n, std::int64_t start = 0);

  std::int64_t n() const { return n_; }
  std::int64_t start() const { return start_; }
  /// Reseeds sample()'s generator; nullopt: Rng's default seed.
  void seed(std::optional<std::uint64_t> seed);
  /// A uniform element (one uniform_index draw), or a uniform one among those `mask` allows.
  std::int64_t sample(const std::optional<pybind11::array>& mask);
  /// Whether x is an integer (a Python int or a numpy integer scalar) of the space.
  bool contains(pybind11::handle x) const;

 private:
  std::int64_t n_;
  std::int64_t start_;
  Rng rng_;
};

}  // namespace rmdp::python
