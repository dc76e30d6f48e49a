#pragma once
// One step of a compilation's breadth-first search: the fluents of a batch of states go to the
// state query in one call, and what comes back for each (derived atoms, the goal test, rewards,
// violated constraints, each allowed ground action with its outcomes) is checked and turned into
// an Expansion: the state's description and its successors, not yet numbered. Committing the
// expansions to the state space in queue order numbers the successors as a sequential search
// would, whichever thread expanded them. Also the initial states the search starts from.

#include <cstddef>
#include <exception>
#include <map>
#include <memory>
#include <set>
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
    AtomId action;  ///< in the action Herbrand base
    FluentSet next;
    double probability;
    double reward;
  };
  std::vector<AtomId> description;  ///< fluents and derived atoms, sorted
  double reward = 0.0;
  bool goal = false;
  bool terminal = false;
  std::vector<Successor> successors;
  /// Raised while expanding the state, after the successors above: reported when committed.
  std::exception_ptr error;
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
  void expand(const std::vector<const FluentSet*>& fluents, std::vector<Expansion>& out);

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
  };
  struct ListedOutcome {
    double probability;
    std::vector<SlotAtom> add, del;
  };
  using GroundAction = std::pair<std::size_t, std::vector<ConstantId>>;

  void expand_one(const FluentSet& fluents, const kb::StateAnswers& answers, Expansion& e);
  void put_ground_atoms(const FluentSet& fluents);
  void check_constraints(const FluentSet& fluents) const;
  void read_state(const FluentSet& fluents, Expansion& e);
  std::vector<ConstantId> constants_of(const kb::GroundAtom& g, const FluentSet& fluents) const;
  bool read_reward_or_terminal(const kb::GroundAtom& g, const FluentSet& fluents, Expansion& e);
  double action_reward(AtomId action) const;
  static bool matches(const std::vector<TemplateTerm>& pattern,
                      const std::vector<ConstantId>& args);
  void add_listed_outcomes(const FluentSet& fluents, Expansion& e);
  std::map<GroundAction, std::vector<const kb::Value*>> computed_outcomes(
      const FluentSet& fluents) const;
  [[noreturn]] void fail_on_term(const kb::Value& t, const FluentSet& fluents) const;
  void add_computed_outcomes(const FluentSet& fluents, const GroundAction& action,
                             const std::vector<const kb::Value*>& rows, Expansion& e);
  double probability_of(const kb::Value& prob, const ActionSchema& a, AtomId action) const;
  static FluentSet apply(const FluentSet& fluents, std::vector<AtomId>& add,
                         std::vector<AtomId>& del);
  /// `effect_reward`: R(s, a, s') of the outcome's own `reward` statements.
  void add_transition(Expansion& e, AtomId action, FluentSet next, double probability,
                      double effect_reward = 0.0) const;
  void add_effect_outcomes(const FluentSet& fluents, std::size_t k, const ConstantId* args,
                           Expansion& e);
  void record_condition(const kb::GroundAtom& g, std::size_t k, const FluentSet& fluents);
  void add_listed(std::size_t k, const std::vector<ConstantId>& args, const FluentSet& fluents);
  void sort_listed();
  void prepare();
  void compile_listed_outcomes();

  std::string describe(const FluentSet& fluents) const;
  std::string action_name(std::size_t k, const std::vector<ConstantId>& args) const;
  AtomId atom_id(PredicateId p, const std::vector<ConstantId>& args, const SourceLocation& at,
                 const std::string& what) const;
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
};

}  // namespace rmdp::domain
