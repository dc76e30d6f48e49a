#include "kb_symbols.hpp"

#include <string>

#include "prolog_program.hpp"

namespace rmdp::domain {

KbSymbols::KbSymbols(kb::Engine& engine, const Domain& d) : vocabulary(d.vocabulary.get()) {
  const model::Vocabulary& v = *vocabulary;
  for (ConstantId c = 0; c < v.num_constants(); ++c) {
    const std::string& name = v.constant(c).name;
    if (is_integer_name(name)) {
      integer_constant[std::stoll(name)] = c;
      constant_value.push_back(kb::Constant::integer(std::stoll(name)));
    } else {
      const kb::Symbol s = engine.symbol(name);
      symbol_constant[s.handle()] = c;
      constant_value.push_back(s);
    }
  }
  for (PredicateId p = 0; p < v.num_predicates(); ++p) {
    const kb::Symbol s = engine.symbol(v.predicate(p).name);
    predicate_symbol.push_back(s);
    symbol_predicate[s.handle()] = p;
  }
  for (std::size_t k = 0; k < d.actions.size(); ++k) {
    listed_action[engine.symbol(generated::listed_action(k)).handle()] = k;
    computed_action[engine.symbol(generated::computed_action(k)).handle()] = k;
  }
  for (const WhenEffect& w : when_effects(d))
    when_condition[engine.symbol(generated::when_condition(w.action)).handle()] = w.action;
  goal = engine.symbol(generated::goal).handle();
  for (std::size_t i = 0; i < d.constraints.size(); ++i)
    violated[engine.symbol(generated::violated(i)).handle()] = i;
  for (std::size_t i = 0; i < d.state_rewards.size(); ++i)
    reward[engine.symbol(generated::reward(i)).handle()] = i;
  for (std::size_t i = 0; i < d.action_rewards.size(); ++i)
    if (d.action_rewards[i].condition)
      action_reward[engine.symbol(generated::action_reward(i)).handle()] = i;
  for (std::size_t i = 0; i < d.terminals.size(); ++i)
    terminal[engine.symbol(generated::terminal(i)).handle()] = i;
}

std::optional<ConstantId> KbSymbols::constant_of(const kb::Constant& c) const {
  if (c.is_integer()) {
    auto it = integer_constant.find(c.as_integer());
    if (it == integer_constant.end()) return std::nullopt;
    return it->second;
  }
  auto it = symbol_constant.find(c.symbol().handle());
  if (it == symbol_constant.end()) return std::nullopt;
  return it->second;
}

std::optional<ConstantId> KbSymbols::constant_of(const kb::Value& value) const {
  if (value.kind() == kb::Value::Kind::integer) {
    auto it = integer_constant.find(value.as_integer());
    if (it != integer_constant.end()) return it->second;
  } else if (value.kind() == kb::Value::Kind::atom) {
    auto c = vocabulary->find_constant(value.name());
    if (c) return c;
  }
  return std::nullopt;
}

}  // namespace rmdp::domain
