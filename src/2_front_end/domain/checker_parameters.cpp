// The checker's part for task parameters: constant, number and count parameters, the numbers of
// the file that name a parameter, and the ranges whose last bound is a count parameter.

#include <sstream>

#include "checker.hpp"
#include "prolog_program.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "task_parameters.hpp"

namespace rmdp::domain {
namespace ast = dsl::ast;
namespace {

std::string count_range(std::uint64_t) {
  return "an integer from 0 to " + std::to_string(max_count);
}

std::optional<Parameter::Kind> numeric_kind(const ast::Parameter& p) {
  if (p.type.name == "number") return Parameter::Kind::number;
  if (p.type.name == "count") return Parameter::Kind::count;
  return std::nullopt;
}

}  // namespace

void Checker::declare_task_values() {
  each<ast::Parameter>([&](const ast::Parameter& p) {
    const auto kind = numeric_kind(p);
    if (!kind || numeric_.contains(p.name.name)) return;  // a duplicate fails in define_parameters
    NumericValue v{*kind, 0.0, task_value(task_, p.name.name), p.default_value.name};
    const bool count = *kind == Parameter::Kind::count;
    if (count) {
      const auto n = parse_count(p.default_value.name);
      if (!n)
        fail(p.default_value.location, "the default of count parameter '" + p.name.name +
                                           "' must be " + count_range(max_count) + ", got '" +
                                           p.default_value.name + "'");
      v.value = static_cast<double>(*n);
    } else {
      const auto x = parse_number(p.default_value.name);
      if (!x)
        fail(p.default_value.location, "the default of number parameter '" + p.name.name +
                                           "' must be a number, got '" + p.default_value.name +
                                           "'");
      v.value = *x;
    }
    if (v.task_text) {
      const std::string& text = *v.task_text;
      if (count) {
        const auto n = parse_count(text);
        if (!n)
          throw TaskParameterError(
              p.name.name, text, "'" + text + "' is not a count (" + count_range(max_count) + ")");
        v.value = static_cast<double>(*n);
      } else {
        const auto x = parse_number(text);
        if (!x) throw TaskParameterError(p.name.name, text, "'" + text + "' is not a number");
        v.value = *x;
      }
    }
    numeric_.emplace(p.name.name, std::move(v));
  });
}

void Checker::resolve_numbers() {
  for (ast::Item& item : file_.items) {
    if (auto* a = std::get_if<ast::Action>(&item)) {
      for (ast::Outcome& o : a->outcomes) {
        resolve(o.probability, "outcome probability");
        resolve_effects(o.effects);
      }
    } else if (auto* r = std::get_if<ast::Reward>(&item)) {
      resolve(r->value, nullptr);
    }
  }
}

void Checker::resolve_effects(std::vector<ast::Effect>& effects) {
  for (ast::Effect& e : effects) {
    if (auto* r = std::get_if<ast::RewardEffect>(&e.node)) {
      resolve(r->value, nullptr);
    } else if (auto* w = std::get_if<ast::WhenEffect>(&e.node)) {
      resolve_effects(w->effects);
    } else if (auto* f = std::get_if<ast::ForallEffect>(&e.node)) {
      resolve_effects(f->effects);
    } else if (auto* p = std::get_if<ast::ProbabilisticEffect>(&e.node)) {
      for (ast::ProbabilisticBranch& b : p->branches) {
        resolve(b.probability, "branch probability");
        resolve_effects(b.effects);
      }
    }
  }
}

void Checker::resolve(ast::Number& n, const char* probability) {
  if (!n.is_parameter()) return;
  const auto it = numeric_.find(n.parameter);
  if (it == numeric_.end()) {
    bool declared = false;
    each<ast::Parameter>([&](const ast::Parameter& p) { declared |= p.name.name == n.parameter; });
    fail(n.location,
         declared ? "'" + n.parameter + "' is a task parameter of a type, not a number parameter"
                  : "unknown number parameter '" + n.parameter + "'");
  }
  const NumericValue& v = it->second;
  n.value = n.complement ? 1.0 - v.value : v.value;
  if (!probability || (n.value >= 0.0 && n.value <= 1.0)) return;
  const std::string problem =
      std::string(probability) + " " + n.spelling + " is " + number(n.value) + ", not in [0, 1]";
  if (v.task_text)
    throw TaskParameterError(n.parameter, *v.task_text,
                             problem + " (at " + where(n.location) + ")");
  fail(n.location, problem + " (" + n.parameter + " = " + v.default_text + ", its default)");
}

std::vector<std::string> Checker::constants_of_item(const ast::ConstantItem& item) const {
  if (!item.last_count) return ast::expand(item);
  const ast::Identifier& name = *item.last_count;
  const auto it = numeric_.find(name.name);
  if (it == numeric_.end() || it->second.kind != Parameter::Kind::count)
    fail(name.location, it != numeric_.end()
                            ? "'" + name.name +
                                  "' is a number parameter; a range's bound must be a count "
                                  "parameter"
                            : "unknown count parameter '" + name.name + "'");
  try {
    return ast::expand(item, static_cast<std::uint64_t>(it->second.value));
  } catch (const dsl::SyntaxError& e) {
    if (it->second.task_text)
      throw TaskParameterError(name.name, *it->second.task_text, e.message());
    fail(item.location, e.message());
  }
}

void Checker::define_parameters() {
  const auto& v = *d_.vocabulary;
  each<ast::Parameter>([&](const ast::Parameter& p) {
    claim_name(p.name, "task parameter");
    if (numeric_kind(p)) {
      const NumericValue& value = numeric_.at(p.name.name);
      d_.parameters.push_back({p.name.name, 0, 0, p.location, value.kind, value.value});
      return;
    }
    const TypeId type = type_of(p.type);
    const ConstantId value = constant_of(p.default_value);
    if (!v.is_subtype(v.constant(value).type, type))
      fail(p.default_value.location, "type mismatch: parameter '" + p.name.name + "' is of type '" +
                                         v.type(type).name + "', but '" + p.default_value.name +
                                         "' is of type '" + v.type(v.constant(value).type).name +
                                         "'");
    d_.parameters.push_back({p.name.name, type, value, p.location});
  });
  std::vector<std::string> declared;
  for (const Parameter& p : d_.parameters) declared.push_back(p.name);
  for (const auto& [name, text] : task_)
    if (std::find(declared.begin(), declared.end(), name) == declared.end())
      throw_unknown_parameter(d_.name, declared, name, text);
}

}  // namespace rmdp::domain
