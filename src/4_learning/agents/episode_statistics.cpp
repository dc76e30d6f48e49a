#include "rmdp/4_learning/agents/episode_statistics.hpp"

namespace rmdp::agents {

const char* to_string(PolicyKind kind) {
  switch (kind) {
    case PolicyKind::concrete:
      return "concrete";
    case PolicyKind::abstract:
      return "abstract";
    case PolicyKind::past:
      return "past";
  }
  return "?";
}

}  // namespace rmdp::agents
