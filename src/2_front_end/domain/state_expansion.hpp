#pragma once
// One step of a compilation's breadth-first search: the fluents of a batch of states go to the
// state query in one call, and what comes back for each (derived atoms, the goal test, rewards,
// violated constraints, each allowed ground action with its outcomes) is checked and turned into
// an Expansion: the state's description and its successors, not yet numbered. Committing the
// expansions to the state space in queue order numbers the successors as a sequential search
// would, whichever thread expanded them. Also the initial states the search starts from.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "effect_evaluation.hpp"
#include "kb_messages.hpp"
#include "kb_symbols.hpp"
#include "prolog_program.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "state_space.hpp"

namespace rmdp::domain {

/// What a compilation's search works with, owned by the compiler. `query` is the state query of
/// the thread that expands with it.
struct SearchContext {
  const Domain& domain;
  kb::Engine& engine;
  const std::string& module;
  const kb::QueryOptions& limits;
  const KbMessages& messages;
  const KbSymbols& symbols;
  const LoadedProgram& program;
  kb::StateQuery& query;
  const model::HerbrandBase& states;
  const model::HerbrandBase& actions;
};

/// What the query says of one state, and its successors in the order a sequential search interns
/// them.
struct Expansion {
  struct Successor {
    AtomId action;        ///< in the action Herbrand base
    std::uint32_t atoms;  ///< its fluent set: the next `atoms` of next_atoms
    std::uint64_t hash;   ///< of its fluent set (StateSpace::hash), made by the expanding thread
    double probability;
    double reward;
  };
  std::vector<AtomId> description;  ///< fluents and derived atoms, sorted
  double reward = 0.0;
  bool goal = false;
  bool terminal = false;
  std::vector<Successor> successors;
  /// The successors' fluent sets one after another, in their order.
  std::vector<AtomId> next_atoms;
  /// Raised while expanding the state, after the successors above: reported when committed.
  std::exception_ptr error;

  /// Empty, as a new one, but keeping the memory of its arrays for the next state.
  void clear();
};

/// Records expansion `e` of state s: its description, then its successors (interned in order,
/// so that new states are numbered as found), then rethrows its error if it has one.
void commit(StateSpace& space, std::size_t s, Expansion& e);

class StateExpander {
 public:
  explicit StateExpander(const SearchContext& context);
  /// With a state query of its own (made on the thread that uses the expander) instead of the
  /// context's.
  StateExpander(const SearchContext& context, std::unique_ptr<kb::StateQuery> query);

  /// Interns b0's states with their probabilities. Throws DomainError when there is none, or for
  /// a binding of the initial condition that is not a constant; kb::Error as the engine reports
  /// it.
  void add_initial_states(StateSpace& space);

  /// Expands the states of `fluents` in one call into the state query: out[i] for fluents[i].
  /// A state that raises an error (a violated constraint, an ill-typed or non-constant answer,
  /// outcomes that are not determined by the ground action or whose probabilities do not sum to
  /// 1: DomainError; a kb::Error translated by the context's messages) gets it as its
  /// Expansion::error and is the last one in `out`.
  void expand(std::span<const Fluents> fluents, std::vector<Expansion>& out);

  /// States checked against every constraint: expanded states x constraints.
  std::size_t constraint_checks() const { return constraint_checks_; }

 private:
  // A ground action allowed in the state: action k, its parameters then its effect variables
  // (listed_args_[offset, offset + parameters + effect variables)).
  struct Listed {
    std::size_t k;
    std::size_t offset;
  };
  // An effect atom of a listed outcome, its variables compiled to slots (the action's parameters,
  // then its effect variables).
  struct SlotAtom {
    const AtomTemplate* source;
    std::vector<std::size_t> slots;  // per argument: a slot, or npos for a constant
    std::string unbound;             // a variable that is no slot, if any (an error when used)
    // With exactly one slot: the id of the atom per constant in it, once looked up (none_id
    // before); its other arguments are constants.
    std::size_t only_slot = static_cast<std::size_t>(-1);
    mutable std::vector<AtomId> ids;
  };
  struct ListedOutcome {
    double probability;
    std::vector<SlotAtom> add, del;
  };
  using GroundAction = std::pair<std::size_t, std::vector<ConstantId>>;
  // What an answer's predicate is to the search (KbSymbols' maps in one), with the index its map
  // gives; and the constraint that it says is violated, if any.
  struct AnswerRole {
    enum class Kind : std::uint8_t {
      other,
      when,
      goal,
      action_reward,
      terminal,
      reward,
      listed,
      derived
    };
    Kind kind = Kind::other;
    std::size_t index = 0;
    std::size_t violated = static_cast<std::size_t>(-1);
  };

  void expand_one(Fluents fluents, const kb::StateAnswers& answers, Expansion& e);
  void check_constraints(Fluents fluents) const;
  void read_state(Fluents fluents, Expansion& e);
  /// The arguments of g as constants, in a buffer reused by the next call.
  const std::vector<ConstantId>& constants_of(const kb::GroundAtom& g, Fluents fluents);
  /// KbSymbols::constant_of, through a table for integers in a dense range.
  std::optional<ConstantId> constant_of(const kb::Constant& c) const;
  double action_reward(AtomId action) const;
  static bool matches(const std::vector<TemplateTerm>& pattern,
                      const std::vector<ConstantId>& args);
  void add_listed_outcomes(Fluents fluents, Expansion& e);
  std::map<GroundAction, std::vector<const kb::Value*>> computed_outcomes(Fluents fluents) const;
  [[noreturn]] void fail_on_term(const kb::Value& t, Fluents fluents) const;
  void add_computed_outcomes(Fluents fluents, const GroundAction& action,
                             const std::vector<const kb::Value*>& rows, Expansion& e);
  double probability_of(const kb::Value& prob, const ActionSchema& a, AtomId action) const;
  /// Appends the fluents after an outcome to `out`: `del` removed, `add` added.
  static void apply(Fluents fluents, std::vector<AtomId>& add, std::vector<AtomId>& del,
                    std::vector<AtomId>& out);
  /// The successor whose fluents are e.next_atoms from `begin` on. `effect_reward`: R(s, a, s')
  /// of the outcome's own `reward` statements.
  void add_transition(Expansion& e, AtomId action, std::size_t begin, double probability,
                      double effect_reward = 0.0) const;
  void add_effect_outcomes(Fluents fluents, std::size_t k, const ConstantId* args, Expansion& e);
  void record_condition(const kb::GroundAtom& g, std::size_t k, Fluents fluents);
  void add_listed(std::size_t k, const std::vector<ConstantId>& args, Fluents fluents);
  void sort_listed();
  void prepare();
  void make_roles();
  void make_lookups();
  const AnswerRole& role_of(std::uintptr_t handle) const;
  void compile_listed_outcomes();

  std::string describe(Fluents fluents) const;
  std::string action_name(std::size_t k, const std::vector<ConstantId>& args) const;
  /// `what()` says where the atom came from, for the error.
  template <class What>
  AtomId atom_id(PredicateId p, std::span<const ConstantId> args, const SourceLocation& at,
                 const What& what) const;
  /// The id of ground action `predicate(args)`.
  AtomId action_id(PredicateId predicate, std::span<const ConstantId> args) const;
  AtomId instantiate(const AtomTemplate& t, const std::map<std::string, ConstantId>& binding,
                     const std::string& action) const;
  AtomId instantiate(const SlotAtom& t, const ConstantId* args, AtomId action) const;
  std::vector<AtomId> effect_atoms(const kb::Value& list, const ActionSchema& a,
                                   AtomId action) const;

  std::unique_ptr<kb::StateQuery> own_query_;
  SearchContext c_;
  const Domain& d_;
  const model::Vocabulary& v_;
  const kb::StateAnswers* answers_ = nullptr;  // of the state being expanded
  std::size_t constraint_checks_ = 0;
  EffectEvaluator effects_;
  std::vector<EffectOutcome> effect_outcomes_;  // reused from one ground action to the next
  std::vector<ConstantId> effect_binding_;
  std::vector<std::size_t> when_base_;  // per action: the number of its first when condition
  // The (action reward, arguments) whose condition holds in the state being expanded (arguments
  // empty for a pattern without arguments).
  std::set<std::pair<std::size_t, std::vector<ConstantId>>> reward_conditions_;
  // The ground actions allowed in the state being expanded, in the order of their answers, then
  // sorted by action and parameters; per action, the last of its entries (npos: none yet).
  std::vector<Listed> listed_;
  std::vector<ConstantId> listed_args_;
  std::vector<std::size_t> last_listed_;
  std::vector<std::vector<ListedOutcome>> listed_outcomes_;  // per action without nested effects
  // The engine's form of each fluent atom met so far, and a batch's fluents in that form.
  std::unordered_map<AtomId, kb::GroundAtom> ground_;
  std::vector<kb::GroundAtom> batch_atoms_;
  std::vector<std::size_t> batch_ends_;
  std::vector<kb::StateAnswers> batch_answers_;
  std::vector<AtomId> add_, del_;  // reused scratch of one outcome
  std::vector<ConstantId> args_;   // of constants_of
  std::int64_t integer_base_ = 0;  // integer_base_ + i holds constant integer_constant_[i]
  std::vector<ConstantId> integer_constant_;
  std::vector<AtomId> action_ids_;  // per action without parameters: its id (else none)
  std::unordered_map<std::uintptr_t, AnswerRole> roles_;
  mutable std::uintptr_t last_handle_ = 0;  // the last role looked up, as answers come in runs
  mutable const AnswerRole* last_role_ = nullptr;
  mutable model::Atom atom_;  // reused for the look-up of an atom's id
};

}  // namespace rmdp::domain
