// rmdp::kb values and their Prolog-like rendering.  See value.hpp.
#include "rmdp/2_front_end/kb/value.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rmdp::kb {

Value Value::integer(std::int64_t v) {
  Value x;
  x.kind_ = Kind::integer;
  x.int_ = v;
  return x;
}
Value Value::floating(double v) {
  Value x;
  x.kind_ = Kind::floating;
  x.float_ = v;
  return x;
}
Value Value::atom(std::string name) {
  Value x;
  x.kind_ = Kind::atom;
  x.text_ = std::move(name);
  return x;
}
Value Value::string(std::string text) {
  Value x;
  x.kind_ = Kind::string;
  x.text_ = std::move(text);
  return x;
}
Value Value::list(std::vector<Value> elements) {
  Value x;
  x.kind_ = Kind::list;
  x.args_ = std::move(elements);
  return x;
}
Value Value::compound(std::string functor, std::vector<Value> args) {
  Value x;
  x.kind_ = Kind::compound;
  x.text_ = std::move(functor);
  x.args_ = std::move(args);
  return x;
}

std::int64_t Value::as_integer() const {
  if (kind_ != Kind::integer)
    throw std::logic_error("rmdp::kb::Value: not an integer: " + to_string());
  return int_;
}
double Value::as_floating() const {
  if (kind_ != Kind::floating)
    throw std::logic_error("rmdp::kb::Value: not a float: " + to_string());
  return float_;
}
const std::string& Value::name() const {
  if (kind_ != Kind::atom && kind_ != Kind::string && kind_ != Kind::compound)
    throw std::logic_error("rmdp::kb::Value: has no name: " + to_string());
  return text_;
}

namespace {
bool plain_atom(const std::string& s) {
  if (s.empty()) return false;
  if (s == "[]" || s == "{}" || s == "!" || s == ";" || s == ",") return s != ",";
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto alnum = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  };
  if (lower(s[0])) return std::all_of(s.begin(), s.end(), alnum);
  static const std::string symbol_chars = "+-*/\\^<>=~:.?@#&$";
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return symbol_chars.find(c) != std::string::npos; });
}
std::string quoted(const std::string& s, char q) {
  std::string out(1, q);
  for (char c : s) {
    if (c == q || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  out += q;
  return out;
}
std::string atom_text(const std::string& s) {
  return plain_atom(s) ? s : quoted(s, '\'');
}
std::string float_text(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  std::string s = os.str();
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}
}  // namespace

std::string Value::to_string() const {
  switch (kind_) {
    case Kind::variable:
      return "_";
    case Kind::integer:
      return std::to_string(int_);
    case Kind::floating:
      return float_text(float_);
    case Kind::atom:
      return atom_text(text_);
    case Kind::string:
      return quoted(text_, '"');
    case Kind::list:
    case Kind::compound: {
      std::string out = kind_ == Kind::list ? "[" : atom_text(text_) + "(";
      for (std::size_t i = 0; i < args_.size(); ++i) {
        if (i) out += ", ";
        out += args_[i].to_string();
      }
      out += kind_ == Kind::list ? "]" : ")";
      return out;
    }
  }
  return "?";
}

const Value& Solutions::at(std::size_t row, std::string_view variable) const {
  const auto it = std::find(variables.begin(), variables.end(), variable);
  if (it == variables.end())
    throw std::out_of_range("rmdp::kb::Solutions: no variable " + std::string(variable));
  return rows.at(row).at(static_cast<std::size_t>(it - variables.begin()));
}

}  // namespace rmdp::kb
