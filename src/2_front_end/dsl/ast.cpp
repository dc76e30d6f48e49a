// Helpers of the public syntax tree: item locations, keyword spellings, constant ranges.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "detail/source.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

namespace rmdp::dsl {

namespace {

// A range bound split into its prefix (the name without its trailing digits) and those digits.
struct Bound {
  std::string prefix;
  std::string digits;
};

Bound split(const std::string& constant) {
  std::size_t i = constant.size();
  while (i > 0 && constant[i - 1] >= '0' && constant[i - 1] <= '9') --i;
  return {constant.substr(0, i), constant.substr(i)};
}

bool zero_padded(const std::string& digits) {
  return digits.size() > 1 && digits.front() == '0';
}

// Ranges over more than 18 digits would overflow; no model needs them.
constexpr std::size_t max_digits = 18;

std::uint64_t value_of(const std::string& digits) {
  return std::stoull(digits);
}

}  // namespace

namespace detail {

std::string range_problem(const std::string& first, const std::string& last) {
  const Bound lo = split(first);
  const Bound hi = split(last);
  if (lo.digits.empty() || hi.digits.empty()) return "both bounds must end in digits";
  if (lo.prefix != hi.prefix) {
    return "the bounds have different prefixes ('" + lo.prefix + "' and '" + hi.prefix + "')";
  }
  if ((zero_padded(lo.digits) || zero_padded(hi.digits)) && lo.digits.size() != hi.digits.size()) {
    return "zero-padded bounds must have the same number of digits";
  }
  if (lo.digits.size() > max_digits || hi.digits.size() > max_digits) {
    return "the bounds have more than 18 digits";
  }
  const std::uint64_t lower = value_of(lo.digits), upper = value_of(hi.digits);
  if (lower > upper) return "the lower bound exceeds the upper bound";
  // Checked here, before any constant is made: a range of 10^12 constants would exhaust memory.
  if (upper - lower >= max_range_constants) {
    return "it holds " + std::to_string(upper - lower + 1) + " constants, more than the limit of " +
           std::to_string(max_range_constants);
  }
  return {};
}

}  // namespace detail

namespace ast {

const SourceLocation& location_of(const Item& item) {
  return std::visit([](const auto& node) -> const SourceLocation& { return node.location; }, item);
}

const char* to_string(PredicateKind kind) {
  switch (kind) {
    case PredicateKind::fluent:
      return "fluent";
    case PredicateKind::derived:
      return "derived";
    case PredicateKind::static_:
      return "static";
    case PredicateKind::action:
      return "action";
  }
  return "?";
}

std::vector<std::string> expand(const ConstantItem& item) {
  if (!item.last) return {item.first.name};
  const std::string problem = detail::range_problem(item.first.name, item.last->name);
  if (!problem.empty()) {
    throw SyntaxError(
        item.location,
        "invalid range '" + item.first.name + ".." + item.last->name + "': " + problem, {});
  }
  const Bound lo = split(item.first.name);
  const Bound hi = split(item.last->name);
  const std::size_t width = zero_padded(lo.digits) || zero_padded(hi.digits) ? lo.digits.size() : 0;
  std::vector<std::string> result;
  const std::uint64_t end = value_of(hi.digits);
  for (std::uint64_t v = value_of(lo.digits);; ++v) {
    std::string digits = std::to_string(v);
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    result.push_back(lo.prefix + digits);
    if (v == end) break;
  }
  return result;
}

std::vector<std::string> expand(const ConstantItem& item, std::uint64_t count) {
  if (!item.last_count) return expand(item);
  const Bound lo = split(item.first.name);
  const std::size_t width = zero_padded(lo.digits) ? lo.digits.size() : 0;
  const std::string range = item.first.name + ".." + lo.prefix + "{" + item.last_count->name + "}";
  const std::string count_digits = std::to_string(count);
  if (width > 0 && count_digits.size() > width)
    throw SyntaxError(item.location,
                      "the range '" + range + "' pads its constants to " + std::to_string(width) +
                          " digits, but " + item.last_count->name + " = " + count_digits +
                          " has more",
                      {});
  const std::uint64_t lower = value_of(lo.digits);
  std::vector<std::string> result;
  if (count < lower) return result;
  if (count - lower >= max_range_constants)
    throw SyntaxError(item.location,
                      "the range '" + range + "' holds " + std::to_string(count - lower + 1) +
                          " constants, more than the limit of " +
                          std::to_string(max_range_constants),
                      {});
  for (std::uint64_t v = lower; v <= count; ++v) {
    std::string digits = std::to_string(v);
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    result.push_back(lo.prefix + digits);
  }
  return result;
}

}  // namespace ast
}  // namespace rmdp::dsl
