#pragma once
// The checker behind check() (domain.hpp): resolves the names of a parsed file into a Domain in
// the order of the file's dependencies (declarations first: domain, types, constants, predicates;
// then what uses them), checking each item as it goes, so that the first error is reported.

#include <cstddef>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::domain {

/// Throws DomainError(message) at `at`: how every check of the checker reports its problem.
[[noreturn]] void fail(const SourceLocation& at, const std::string& message);

/// A number as the checker's messages write it: up to 12 significant digits, no trailing zeros.
std::string number(double x);

class Checker {
 public:
  /// `task` gives the values of number and count parameters (checked here) and is kept for
  /// its names (checked against the declared parameters).
  Checker(const dsl::ast::File& file, const TaskAssignment& task) : file_(file), task_(task) {}
  /// The checked domain; throws DomainError at the first problem.
  Domain run();

 private:
  template <class T, class F>
  void each(F&& f) {
    for (const dsl::ast::Item& item : file_.items)
      if (const T* x = std::get_if<T>(&item)) f(*x);
  }

  // Declarations.
  void declare_domain();
  void declare_types();
  /// No pending type can be added: an unknown supertype, or a cycle.
  [[noreturn]] void fail_on_type_hierarchy(
      const std::vector<const dsl::ast::TypeDecl*>& pending) const;
  void declare_constants();
  void declare_predicates();
  void claim_name(const dsl::ast::Identifier& id, const char* what);
  PredicateId add_predicate(const dsl::ast::Signature& s, model::PredicateKind kind,
                            StateRole role);

  // Names in use.
  TypeId type_of(const dsl::ast::Identifier& id) const;
  ConstantId constant_of(const dsl::ast::Identifier& id) const;
  std::vector<TypeId> types_of(const dsl::ast::Signature& s) const;
  /// A state predicate given by name, checked for role and arity.
  PredicateId fluent_of(const dsl::ast::Identifier& id, std::size_t arity, const char* use) const;
  static void check_arity(const dsl::ast::Identifier& id, std::size_t expected, std::size_t given);
  void check_constant_type(const dsl::ast::Identifier& c, ConstantId id, TypeId expected,
                           const std::string& pred, std::size_t position) const;
  /// `params` maps a variable to its declared type (action parameters); other variables are free.
  AtomTemplate make_template(const dsl::ast::Atom& atom,
                             const std::map<std::string, TypeId>& params, const char* use,
                             bool allow_variables = true) const;

  // Definitions.
  // Task parameters (checker_parameters.cpp).
  /// The values of number and count parameters: the task's, else the defaults.
  void declare_task_values();
  /// Every parameter name written as an amount gets its value (probabilities checked in [0, 1]).
  void resolve_numbers();
  void resolve_effects(std::vector<dsl::ast::Effect>& effects);
  void resolve(dsl::ast::Number& n, const char* probability);
  /// The constants of a `constants` item; a count range's for its parameter's value.
  std::vector<std::string> constants_of_item(const dsl::ast::ConstantItem& item) const;
  void define_parameters();
  void define_facts();
  void define_knowledge_base();  ///< kb blocks and files, constraints
  void define_actions();
  ActionSchema define_action(const dsl::ast::Action& a, PredicateId p) const;
  /// The checked statements of a nested effect block of action `action`; `scope` maps the
  /// action's parameters and the enclosing forall variables to their types (the first
  /// `parameters` entries of `names` are the parameters), `depth` is the block's nesting.
  std::vector<EffectSchema> define_effects(const std::vector<dsl::ast::Effect>& effects,
                                           std::map<std::string, TypeId>& scope,
                                           std::vector<std::string>& names, std::size_t parameters,
                                           const std::string& action, std::size_t depth) const;
  EffectSchema define_effect(const dsl::ast::Effect& effect, std::map<std::string, TypeId>& scope,
                             std::vector<std::string>& names, std::size_t parameters,
                             const std::string& action, std::size_t depth) const;
  static void check_forall_names(const ActionSchema& a, const std::string& action);
  EffectSchema define_forall(const dsl::ast::ForallEffect& forall,
                             std::map<std::string, TypeId>& scope, std::vector<std::string>& names,
                             std::size_t parameters, const std::string& action,
                             std::size_t depth) const;
  EffectSchema define_probabilistic(const dsl::ast::ProbabilisticEffect& p,
                                    std::map<std::string, TypeId>& scope,
                                    std::vector<std::string>& names, std::size_t parameters,
                                    const std::string& action, std::size_t depth) const;
  void define_rewards();
  ActionReward define_action_reward(const dsl::ast::Reward& r) const;
  void define_terminals();
  void define_goal_and_initial();
  void define_discount_and_horizon();
  /// The Prolog texts, before the engine reads them (see prolog_text.hpp).
  void scan_prolog_texts() const;

  /// A copy whose numbers resolve_numbers() sets to the task's values.
  dsl::ast::File file_;
  const TaskAssignment& task_;
  struct NumericValue {
    Parameter::Kind kind = Parameter::Kind::number;
    double value = 0.0;
    const std::string* task_text = nullptr;  ///< the task's value, or null for the default
    std::string default_text;
  };
  std::map<std::string, NumericValue> numeric_;
  Domain d_;
  std::unordered_map<std::string, std::pair<std::string, SourceLocation>> names_;
};

}  // namespace rmdp::domain
