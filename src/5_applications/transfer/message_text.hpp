#pragma once
// How the messages of the transfer module name strings and places in a policy file.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rmdp::transfer::detail {

inline std::string in_quotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

inline std::string join_quoted(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + in_quotes(items[i]);
  return out + "]";
}

inline std::string state_where(std::size_t i) {
  return "states[" + std::to_string(i) + "]";
}

}  // namespace rmdp::transfer::detail
