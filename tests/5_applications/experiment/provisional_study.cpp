// Stand-ins for the experiment file's functions until that part is merged (removed then).
#include <algorithm>

#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/study.hpp"

namespace rmdp::experiment {
std::size_t Study::num_stages() const {
  std::size_t n = 0;
  for (const RunSpec& run : runs) n = std::max(n, run.stage + 1);
  return n;
}
std::optional<std::string> first_difference(const std::string& a, const std::string& b) {
  if (a == b) return std::nullopt;
  return "resolved: was " + a + ", now " + b;
}
}  // namespace rmdp::experiment
