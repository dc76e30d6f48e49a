#pragma once
// The report's figures as gnuplot scripts that hold their data: learning curves with 95% CI bands
// per task (and per domain over its tasks), the evaluated values with V*, S2L-RL's policy usage,
// and transfer matrices as heat maps. Each script draws SVG, PNG or PDF (docs/experiments.md), its
// key outside the data.

#include <cstddef>
#include <string>
#include <vector>

#include "rmdp/5_applications/experiment/curves.hpp"
#include "rmdp/5_applications/experiment/transfer_matrix.hpp"

namespace rmdp::experiment {

struct FigureScript {
  std::string name;  ///< file stem: "learning_navigation_task0", "transfer_s2l_reuse", ...
  std::string
      script;  ///< the gnuplot script; `format` ('svg' | 'png' | 'pdf') is set by the caller
};

/// The scripts, in the order of the groups. The smoothed curves (returns, policy usage) are drawn
/// at `window` (one of the curves' windows); values and cumulative returns unsmoothed.
std::vector<FigureScript> figure_scripts(const std::vector<Curve>& curves,
                                         const std::vector<TransferMatrix>& matrices,
                                         std::size_t window);

/// `text` with every character but letters, digits, '-' and '_' replaced by '_': a file name.
std::string file_stem(const std::string& text);

}  // namespace rmdp::experiment
