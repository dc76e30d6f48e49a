#pragma once
// PPDDL numbers and their DSL spellings. PPDDL (as mdpsim reads it) writes integers, decimals
// (also `.5`) and rationals `1/3`; the DSL writes [+-]digits[.digits][e[+-]digits]. A lowered
// number keeps its PPDDL spelling when the DSL can read it, and is otherwise spelt so that the
// DSL reads back exactly its value (the printer writes spellings).

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <regex>
#include <string>
#include <system_error>

namespace rmdp::ppddl::detail {

/// The shortest spelling that reads back as exactly `value`.
inline std::string exact_spelling(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// `value` rounded to 12 significant digits and spelt that way (a remainder 1 - 0.9 is 0.1).
inline std::string rounded_spelling(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::general, 12);
  return std::string(buffer.data(), result.ptr);
}

/// The value of a PPDDL number token, or nothing when the token is not a number.
inline std::optional<double> parse_number(const std::string& text) {
  static const std::regex decimal(R"([+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+))");
  static const std::regex rational(R"([+-]?[0-9]+/[0-9]+)");
  if (std::regex_match(text, rational)) {
    const std::size_t slash = text.find('/');
    const double n = std::stod(text.substr(0, slash));
    const double d = std::stod(text.substr(slash + 1));
    if (d == 0.0) return std::nullopt;
    return n / d;
  }
  if (!std::regex_match(text, decimal)) return std::nullopt;
  const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
  double value = 0.0;
  const auto [end, error] = std::from_chars(begin, text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

/// The spelling of a lowered number: PPDDL's when the DSL reads it, else an exact one.
inline std::string dsl_spelling(const std::string& text, double value) {
  static const std::regex dsl(R"([+-]?[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  if (std::regex_match(text, dsl)) return text;
  return exact_spelling(value);
}

/// The spelling of the negated number.
inline std::string negated_spelling(const std::string& spelling) {
  if (spelling.empty()) return spelling;
  if (spelling[0] == '-') return spelling.substr(1);
  if (spelling[0] == '+') return "-" + spelling.substr(1);
  return "-" + spelling;
}

}  // namespace rmdp::ppddl::detail
