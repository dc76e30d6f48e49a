#pragma once
// The sidecar of a PPDDL domain: a small TOML file with what PPDDL does not state,
//
//   discount = 0.9   # in [0, 1)
//   horizon = 40     # an integer, at least 1
//
// both optional; flags given beside it override its values.

#include <cstddef>
#include <filesystem>
#include <optional>

namespace rmdp::cli {

struct Sidecar {
  std::optional<double> discount;
  std::optional<std::size_t> horizon;
};

/// The sidecar at `path`. Throws rmdp::Error "--sidecar PATH:LINE:COL: PROBLEM" for a syntax error,
/// a key other than discount and horizon, a value of the wrong type or out of range, and
/// "--sidecar PATH: cannot read it" for a file that cannot be read.
Sidecar read_sidecar(const std::filesystem::path& path);

}  // namespace rmdp::cli
