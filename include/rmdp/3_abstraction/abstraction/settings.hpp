#pragma once
// How much is abstracted, and how abstract states are read.

#include <compare>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"

namespace rmdp::abstraction {

/// Bad abstraction input other than settings: an abstract state or action that does not parse, a
/// conjunction whose symmetry search or grounding exceeds its limit. what() names the offending
/// item. Bad settings are rmdp::SettingsError, naming the AbstractionSettings field.
class AbstractionError : public Error {
 public:
  using Error::Error;
};

/// Which ground states one abstract state stands for.
enum class Semantics {
  /// The paper's (Section 3.1): two ground states share an abstract state when their abstracted
  /// descriptions are variants, i.e. equal up to a bijective, type-respecting renaming of
  /// variables.
  variant,
  /// The existential reading: the abstracted description is first reduced to its core under
  /// theta-subsumption, so `seeDoor(Y) ∧ seeDoor(Z) ∧ appGoal(Y)` and `seeDoor(Y) ∧ appGoal(Y)`
  /// are one abstract state. Coarser than `variant`.
  core,
};

/// The substitutions allowed when an abstract state is grounded (Section 3's DNF), used by
/// partition verification and by ground_states().
enum class Substitution {
  /// The paper's: any type-respecting substitution, two variables may take the same constant.
  plain,
  /// Object identity: distinct variables take distinct constants.
  injective,
};

/// What the arguments of an abstract action are (Sections 3.1 and 5.1; docs/abstraction.md,
/// "Linked abstract actions").
enum class ActionVariables {
  /// The default: alpha names an action predicate, each argument of an abstracted type a fresh
  /// variable. alpha depends on the ground action alone: goToDoor(d5) -> goToDoor(X) in every
  /// state.
  fresh,
  /// alpha of a ground action a taken in s: each abstracted constant of a that occurs in s's
  /// abstracted description becomes the variable sigma uses for it, every other one a fresh
  /// variable named after sigma's. Depends on (s, a): goToDoor(d5) -> goToDoor(Y) where d5 is
  /// sigma's Y, goToDoor(Z) where d5 is not seen.
  linked,
};

/// An abstract state with an atom of `predicate` does not explore the abstract actions of the
/// action predicate `action` (AbstractionSettings::explore_except). Text form "PREDICATE:ACTION".
struct ExploreExclusion {
  std::string predicate;
  std::string action;
  friend bool operator==(const ExploreExclusion&, const ExploreExclusion&) = default;
  friend auto operator<=>(const ExploreExclusion&, const ExploreExclusion&) = default;
};

/// "inRoom:goToMarkerAppGoal".
std::string to_string(const ExploreExclusion& exclusion);
/// The text form back: exactly one ':' with a non-empty name on each side; nullopt otherwise.
std::optional<ExploreExclusion> explore_exclusion_from_string(std::string_view text);

/// The amount of abstraction of a run. The defaults are the paper's abstraction.
struct AbstractionSettings {
  /// Types whose constants are replaced by variables (a listed type covers its subtypes); the
  /// constants of every other type stay ground. nullopt (the default) abstracts every type; an
  /// empty list abstracts nothing.
  std::optional<std::vector<std::string>> abstracted_types;
  /// State predicates dropped from the description before abstracting (default: none). Only
  /// observed predicates are ever described, so leaving out an unobserved one changes nothing.
  std::vector<std::string> left_out_predicates;
  /// Which abstract actions an abstract state explores (Section 5.1: "the agent takes into
  /// consideration such restrictions and explore just 8 abstract actions for each abstract
  /// state"). Empty (the default): the abstract actions instantiable in some non-goal member of
  /// S_sigma. Otherwise these state predicates form sigma's context — the atoms of sigma with one
  /// of them, variables ignored — and sigma explores every abstract action instantiable in some
  /// non-goal state whose sigma has the same context: on the navigation domain,
  /// {inRoom, inCorridor} gives the 8 actions possible in rooms / in corridors.
  std::vector<std::string> explore_by;
  /// Every abstract action of A_ab is explored in every sigma with a non-goal member, less those
  /// of explore_except, instead of the instantiable ones. The paper's agent "explore[s] just 8
  /// abstract actions for each abstract state" (Section 5.1): all 10 action predicates of the
  /// navigation domain less the two each kind of region rules out, which explore_except states.
  /// An alpha that s cannot instantiate is grounded by the fallback (a uniform action of A^s).
  /// Combined with a non-empty explore_by it is a SettingsError naming
  /// AbstractionSettings::explore_by (explore_by would have no effect), and with
  /// ActionVariables::linked one naming AbstractionSettings::explore_all (a linked alpha names
  /// the variables of the sigma it was taken in, so A_ab is no set common to every sigma).
  bool explore_all = false;
  /// Abstract actions ruled out by an atom of sigma: a sigma with an atom of `predicate` (a state
  /// predicate of the description) does not explore the abstract actions of the action predicate
  /// `action`. Applies with and without explore_all and after explore_by's grouping. The paper's
  /// restrictions on navigation: "inRoom:goToMarkerAppGoal", "inRoom:goToMarkerAwayGoal",
  /// "inCorridor:goToEmptyAppGoal", "inCorridor:goToEmptyAwayGoal". Empty by default.
  std::vector<ExploreExclusion> explore_except;
  Semantics semantics = Semantics::variant;
  /// Used by verification and ground_states(); the abstraction map itself does not depend on it.
  Substitution substitution = Substitution::plain;
  /// Fresh (default) or linked abstract actions.
  ActionVariables action_variables = ActionVariables::fresh;
};

/// The names of the values, as to_string() prints them and files store them: "variant" | "core",
/// "plain" | "injective", "fresh" | "linked". nullopt for any other name.
std::optional<Semantics> semantics_from_name(std::string_view name);
std::optional<Substitution> substitution_from_name(std::string_view name);
std::optional<ActionVariables> action_variables_from_name(std::string_view name);
const char* to_string(Semantics semantics);
const char* to_string(Substitution substitution);
const char* to_string(ActionVariables action_variables);

/// The settings resolved against a vocabulary and an observed-predicate mask: what the
/// abstraction of a ground description keeps and what it replaces.
struct DescriptionView {
  /// Per ConstantId: the constant is replaced by a variable (its type, or a supertype, is
  /// abstracted).
  std::vector<bool> abstracted_constant;
  /// Per TypeId: constants of exactly this type are abstracted.
  std::vector<bool> abstracted_type;
  /// Per PredicateId: a state predicate that is observed and not left out (part of the
  /// description).
  std::vector<bool> described;
  /// Per PredicateId: one of AbstractionSettings::explore_by.
  std::vector<bool> explore_context;
  /// AbstractionSettings::explore_except resolved: (state predicate, action predicate) pairs.
  std::vector<std::pair<PredicateId, PredicateId>> explore_exclusions;

  bool is_described(PredicateId p) const { return p < described.size() && described[p]; }
};

/// Resolves `settings` against `vocabulary`. `observed` is per PredicateId (the compiled task's
/// mask); empty means every state predicate is observed. Throws rmdp::SettingsError naming the
/// field (AbstractionSettings::abstracted_types, ::left_out_predicates, ::explore_by,
/// ::explore_except, ::explore_all) on an unknown type, an unknown predicate, an action predicate
/// among the left-out ones, an explore_by predicate or explore_except state predicate outside the
/// description, an explore_except action that is no action predicate, explore_all with explore_by
/// or with linked action variables; std::invalid_argument when `observed` is neither empty nor one
/// entry per predicate.
DescriptionView resolve(const AbstractionSettings& settings, const model::Vocabulary& vocabulary,
                        const std::vector<bool>& observed = {});

}  // namespace rmdp::abstraction
