// The tables through which an expander reads a state's answers and instantiates its outcomes,
// made once per expander: each answer predicate's role, the integer constants, the ids of the
// actions without parameters and of the effect atoms with one slot.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>

#include "rmdp/1_model/model/model_error.hpp"
#include "state_expansion.hpp"

namespace rmdp::domain {
namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

}  // namespace

// Each answer predicate's role, in the order read_state once tried KbSymbols' maps: the first
// map that holds a predicate decides (the later ones are written first and overwritten).
void StateExpander::make_roles() {
  using Kind = AnswerRole::Kind;
  const KbSymbols& sym = c_.symbols;
  const auto put = [&](const std::unordered_map<std::uintptr_t, std::size_t>& map, Kind kind) {
    for (const auto& [h, index] : map) {
      AnswerRole& r = roles_[h];
      r.kind = kind;
      r.index = index;
    }
  };
  for (const auto& [h, p] : sym.symbol_predicate) {
    AnswerRole& r = roles_[h];
    r.kind = Kind::derived;
    r.index = p;
  }
  put(sym.listed_action, Kind::listed);
  put(sym.reward, Kind::reward);
  put(sym.terminal, Kind::terminal);
  put(sym.action_reward, Kind::action_reward);
  roles_[sym.goal].kind = Kind::goal;
  put(sym.when_condition, Kind::when);
  for (const auto& [h, index] : sym.violated) roles_[h].violated = index;
}

// The look-ups made per answer and per outcome, as tables: the integer constants when their range
// is dense, the ids of the actions without parameters, and per one-slot effect atom its ids.
void StateExpander::make_lookups() {
  const auto& integers = c_.symbols.integer_constant;
  if (!integers.empty()) {
    std::int64_t low = integers.begin()->first, high = low;
    for (const auto& [value, c] : integers) {
      low = std::min(low, value);
      high = std::max(high, value);
    }
    const auto range = static_cast<std::uint64_t>(high) - static_cast<std::uint64_t>(low);
    if (range < 4 * integers.size() + 64) {
      integer_base_ = low;
      integer_constant_.assign(range + 1, std::numeric_limits<ConstantId>::max());
      for (const auto& [value, c] : integers)
        integer_constant_[static_cast<std::uint64_t>(value) - static_cast<std::uint64_t>(low)] = c;
    }
  }
  action_ids_.assign(d_.actions.size(), std::numeric_limits<AtomId>::max());
  for (std::size_t k = 0; k < d_.actions.size(); ++k) try {
      if (d_.actions[k].parameters.empty()) action_ids_[k] = action_id(d_.actions[k].predicate, {});
    } catch (const model::VocabularyError&) {
      // Left to the look-up when the action is allowed, which reports it as before.
    }
  const std::size_t constants = v_.num_constants();
  if (constants > 4096) return;
  for (auto& outcomes : listed_outcomes_)
    for (ListedOutcome& o : outcomes)
      for (auto* atoms : {&o.add, &o.del})
        for (SlotAtom& t : *atoms) {
          if (!t.unbound.empty()) continue;
          std::size_t slots = 0;
          for (std::size_t i = 0; i < t.slots.size(); ++i)
            if (t.slots[i] != npos) {
              ++slots;
              t.only_slot = i;
            }
          if (slots != 1) {
            t.only_slot = npos;
            continue;
          }
          t.only_slot = t.slots[t.only_slot];  // the slot itself
          t.ids.assign(constants, std::numeric_limits<AtomId>::max());
        }
}

std::optional<ConstantId> StateExpander::constant_of(const kb::Constant& c) const {
  if (c.is_integer() && !integer_constant_.empty()) {
    const std::uint64_t i =
        static_cast<std::uint64_t>(c.as_integer()) - static_cast<std::uint64_t>(integer_base_);
    if (i >= integer_constant_.size()) return std::nullopt;
    const ConstantId id = integer_constant_[i];
    if (id == std::numeric_limits<ConstantId>::max()) return std::nullopt;
    return id;
  }
  return c_.symbols.constant_of(c);
}

const StateExpander::AnswerRole& StateExpander::role_of(std::uintptr_t handle) const {
  static const AnswerRole none;
  if (last_role_ != nullptr && last_handle_ == handle) return *last_role_;
  const auto it = roles_.find(handle);
  if (it == roles_.end()) return none;
  last_handle_ = handle;
  last_role_ = &it->second;
  return it->second;
}

}  // namespace rmdp::domain
