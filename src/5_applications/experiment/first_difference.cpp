// first_difference: where two resolved experiments differ, named by the key's path.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "rmdp/5_applications/experiment/experiment_file.hpp"

namespace rmdp::experiment {
namespace {

std::string shown(const nlohmann::json& value) {
  return value.dump();
}

std::string joined(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::optional<std::string> difference(const nlohmann::json& was, const nlohmann::json& now,
                                      const std::string& path) {
  if (was.is_object() && now.is_object()) {
    // nlohmann::json keeps object keys sorted: walk both in step.
    auto a = was.begin();
    auto b = now.begin();
    while (a != was.end() || b != now.end()) {
      if (b == now.end() || (a != was.end() && a.key() < b.key()))
        return joined(path, a.key()) + ": removed";
      if (a == was.end() || b.key() < a.key()) return joined(path, b.key()) + ": added";
      if (auto found = difference(a.value(), b.value(), joined(path, a.key()))) return found;
      ++a;
      ++b;
    }
    return std::nullopt;
  }
  if (was.is_array() && now.is_array()) {
    for (std::size_t i = 0; i < was.size() || i < now.size(); ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      if (i >= now.size()) return at + ": removed";
      if (i >= was.size()) return at + ": added";
      if (auto found = difference(was[i], now[i], at)) return found;
    }
    return std::nullopt;
  }
  if (was == now) return std::nullopt;
  return (path.empty() ? std::string("(the whole experiment)") : path) + ": was " + shown(was) +
         ", now " + shown(now);
}

/// The top level in the order a user reads a change: the tables written as such ([experiment],
/// [defaults]) before the domains and the entries whose resolved values they set.
std::optional<std::string> top_level_difference(const nlohmann::json& was,
                                                const nlohmann::json& now) {
  if (!was.is_object() || !now.is_object()) return difference(was, now, "");
  for (const char* key : {"experiment", "defaults"}) {
    const bool in_was = was.contains(key);
    const bool in_now = now.contains(key);
    if (in_was && !in_now) return std::string(key) + ": removed";
    if (!in_was && in_now) return std::string(key) + ": added";
    if (in_was)
      if (auto found = difference(was[key], now[key], key)) return found;
  }
  return difference(was, now, "");
}

}  // namespace

std::optional<std::string> first_difference(const std::string& old_resolved,
                                            const std::string& new_resolved) {
  if (old_resolved == new_resolved) return std::nullopt;
  const nlohmann::json was = nlohmann::json::parse(old_resolved, nullptr, false);
  const nlohmann::json now = nlohmann::json::parse(new_resolved, nullptr, false);
  if (was.is_discarded() || now.is_discarded())
    return std::string("(the whole experiment): ") + (was.is_discarded() ? "the old" : "the new") +
           " resolved experiment is not JSON";
  return top_level_difference(was, now);
}

}  // namespace rmdp::experiment
