#include "task_parameters.hpp"

#include <algorithm>

namespace rmdp::domain {

TaskParameterError::TaskParameterError(std::string parameter, std::string value,
                                       std::string problem)
    : Error("task parameter '" + parameter + "' = '" + value + "': " + problem),
      parameter_(std::move(parameter)),
      value_(std::move(value)),
      problem_(std::move(problem)) {}

std::vector<std::pair<std::string, std::string>> resolve_task_parameters(
    const Domain& domain, const TaskAssignment& task) {
  const model::Vocabulary& v = *domain.vocabulary;
  std::vector<ConstantId> value;
  for (const Parameter& p : domain.parameters) value.push_back(p.default_value);
  for (const auto& [name, text] : task) {
    auto it = std::find_if(domain.parameters.begin(), domain.parameters.end(),
                           [&wanted = name](const Parameter& p) { return p.name == wanted; });
    if (it == domain.parameters.end()) {
      std::string names;
      for (const Parameter& p : domain.parameters) names += (names.empty() ? "" : ", ") + p.name;
      throw TaskParameterError(
          name, text,
          "the domain '" + domain.name + "' has no task parameter '" + name + "' (" +
              (names.empty() ? std::string("it has no parameters") : "its parameters: " + names) +
              ")");
    }
    auto c = v.find_constant(text);
    if (!c || !v.is_subtype(v.constant(*c).type, it->type))
      throw TaskParameterError(
          name, text, "'" + text + "' is not a constant of type '" + v.type(it->type).name + "'");
    value[static_cast<std::size_t>(it - domain.parameters.begin())] = *c;
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < domain.parameters.size(); ++i)
    out.emplace_back(domain.parameters[i].name, v.constant(value[i]).name);
  return out;
}

}  // namespace rmdp::domain
