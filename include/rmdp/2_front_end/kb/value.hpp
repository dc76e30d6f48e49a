// rmdp::kb values: Prolog terms as plain C++ values, and the solutions of a query.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rmdp::kb {

// A Prolog term converted to a plain C++ value (deep copy).
class Value {
 public:
  enum class Kind : std::uint8_t { variable, integer, floating, atom, string, list, compound };

  Value() = default;  // an unbound variable
  static Value integer(std::int64_t v);
  static Value floating(double v);
  static Value atom(std::string name);
  static Value string(std::string text);
  static Value list(std::vector<Value> elements);
  static Value compound(std::string functor, std::vector<Value> args);

  [[nodiscard]] Kind kind() const noexcept { return kind_; }
  [[nodiscard]] bool is_variable() const noexcept { return kind_ == Kind::variable; }
  [[nodiscard]] std::int64_t as_integer() const;  // throws std::logic_error on kind mismatch
  [[nodiscard]] double as_floating() const;
  // Atom name, string text or compound functor name.
  [[nodiscard]] const std::string& name() const;
  // List elements or compound arguments.
  [[nodiscard]] std::span<const Value> args() const noexcept { return args_; }
  [[nodiscard]] std::size_t arity() const noexcept { return args_.size(); }

  // Prolog-like rendering: foo(bar, [1, 2], "s"), quoted atoms where needed.
  [[nodiscard]] std::string to_string() const;

  friend bool operator==(const Value&, const Value&) = default;

 private:
  Kind kind_ = Kind::variable;
  std::int64_t int_ = 0;
  double float_ = 0.0;
  std::string text_;
  std::vector<Value> args_;
};

// Solutions of a query: one row per solution, one Value per named
// variable (variables whose name starts with '_' are not reported).
struct Solutions {
  std::vector<std::string> variables;
  std::vector<std::vector<Value>> rows;

  [[nodiscard]] std::size_t size() const noexcept { return rows.size(); }
  [[nodiscard]] bool empty() const noexcept { return rows.empty(); }
  // Value of `variable` in row `row`; throws std::out_of_range.
  [[nodiscard]] const Value& at(std::size_t row, std::string_view variable) const;
};

}  // namespace rmdp::kb
