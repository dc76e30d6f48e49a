#pragma once
// The engine's symbols for a domain's vocabulary and for the generated predicates, both ways: to
// hand a state's atoms to the engine, and to read the state query's answers back as ids.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::domain {

struct KbSymbols {
  /// Interns every constant and predicate of the domain's vocabulary and every generated
  /// predicate (prolog_program.hpp) with `engine`.
  KbSymbols(kb::Engine& engine, const Domain& domain);

  /// The constant of the vocabulary that an answer holds, if any.
  std::optional<ConstantId> constant_of(const kb::Constant& c) const;
  std::optional<ConstantId> constant_of(const kb::Value& value) const;

  const model::Vocabulary* vocabulary;
  std::vector<kb::Constant> constant_value;  ///< per ConstantId
  std::vector<kb::Symbol> predicate_symbol;  ///< per PredicateId
  std::unordered_map<std::uintptr_t, ConstantId> symbol_constant;
  std::unordered_map<std::int64_t, ConstantId> integer_constant;
  std::unordered_map<std::uintptr_t, PredicateId> symbol_predicate;
  /// Symbol handle -> index of the action, constraint or state reward it was generated for.
  std::unordered_map<std::uintptr_t, std::size_t> listed_action, computed_action;
  std::unordered_map<std::uintptr_t, std::size_t> violated, reward;
  /// Symbol handle -> index of the action whose `when` conditions it answers.
  std::unordered_map<std::uintptr_t, std::size_t> when_condition;
  /// Symbol handle -> index of the action reward (with a condition) or terminal condition.
  std::unordered_map<std::uintptr_t, std::size_t> action_reward, terminal;
  std::uintptr_t goal = 0;
};

}  // namespace rmdp::domain
