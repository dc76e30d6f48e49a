#include "task_parameters.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

namespace rmdp::domain {

TaskParameterError::TaskParameterError(std::string parameter, std::string value,
                                       std::string problem)
    : Error("task parameter '" + parameter + "' = '" + value + "': " + problem),
      parameter_(std::move(parameter)),
      value_(std::move(value)),
      problem_(std::move(problem)) {}

std::optional<double> parse_number(const std::string& text) {
  std::string_view s = text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  // The grammar's numbers: digits first (after a sign), no "inf", "nan" or hexadecimal.
  const std::size_t first = !s.empty() && s.front() == '-' ? 1 : 0;
  if (s.size() <= first || s[first] < '0' || s[first] > '9') return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (error != std::errc() || end != s.data() + s.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

std::optional<std::uint64_t> parse_count(const std::string& text) {
  if (text.empty() || text.size() > 7 || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const std::uint64_t value = std::stoull(text);
  if (value > max_count) return std::nullopt;
  return value;
}

std::string number_text(double value) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, end);
  if (text.find_first_of(".") == std::string::npos) {
    const std::size_t e = text.find('e');
    text.insert(e == std::string::npos ? text.size() : e, ".0");
  }
  return text;
}

const std::string* task_value(const TaskAssignment& task, const std::string& name) {
  const std::string* value = nullptr;
  for (const auto& [n, v] : task)
    if (n == name) value = &v;
  return value;
}

void throw_unknown_parameter(const std::string& domain, const std::vector<std::string>& declared,
                             const std::string& name, const std::string& value) {
  std::string names;
  for (const std::string& p : declared) names += (names.empty() ? "" : ", ") + p;
  throw TaskParameterError(
      name, value,
      "the domain '" + domain + "' has no task parameter '" + name + "' (" +
          (names.empty() ? std::string("it has no parameters") : "its parameters: " + names) + ")");
}

namespace {

// The text of the value a number or count parameter was checked with; throws unless `given`
// (a value of the task) is a value of the parameter's kind and, when it is the last assignment
// of the name (`last`), the value the domain was checked with.
std::string checked_value(const Parameter& p, const std::string* given, bool last = true) {
  const bool count = p.kind == Parameter::Kind::count;
  const std::string text =
      count ? std::to_string(static_cast<std::uint64_t>(p.value)) : number_text(p.value);
  if (!given) return text;
  if (count) {
    const auto n = parse_count(*given);
    if (!n)
      throw TaskParameterError(p.name, *given,
                               "'" + *given + "' is not a count (an integer from 0 to " +
                                   std::to_string(max_count) + ")");
    if (!last || static_cast<double>(*n) == p.value) return text;
  } else {
    const auto x = parse_number(*given);
    if (!x) throw TaskParameterError(p.name, *given, "'" + *given + "' is not a number");
    if (!last || *x == p.value) return text;
  }
  throw TaskParameterError(p.name, *given,
                           "the domain was checked with " + p.name + " = " + text +
                               "; check it for this task (domain::check(file, task) or "
                               "load_domain(path, task))");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> resolve_task_parameters(
    const Domain& domain, const TaskAssignment& task) {
  const model::Vocabulary& v = *domain.vocabulary;
  std::vector<std::string> declared;
  for (const Parameter& p : domain.parameters) declared.push_back(p.name);
  std::vector<std::string> value;
  for (const Parameter& p : domain.parameters)
    value.push_back(p.kind == Parameter::Kind::constant ? v.constant(p.default_value).name
                                                        : checked_value(p, nullptr));
  // Every assignment in order, also those a later one overrides.
  for (const auto& [name, text] : task) {
    const auto it = std::find(declared.begin(), declared.end(), name);
    if (it == declared.end()) throw_unknown_parameter(domain.name, declared, name, text);
    const std::size_t i = static_cast<std::size_t>(it - declared.begin());
    const Parameter& p = domain.parameters[i];
    if (p.kind != Parameter::Kind::constant) {
      value[i] = checked_value(p, &text, task_value(task, name) == &text);
      continue;
    }
    auto c = v.find_constant(text);
    if (!c || !v.is_subtype(v.constant(*c).type, p.type))
      throw TaskParameterError(
          name, text, "'" + text + "' is not a constant of type '" + v.type(p.type).name + "'");
    value[i] = v.constant(*c).name;
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < declared.size(); ++i) out.emplace_back(declared[i], value[i]);
  return out;
}

}  // namespace rmdp::domain
