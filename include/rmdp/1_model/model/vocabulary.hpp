#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/ids.hpp"

namespace rmdp::model {

/// Whether a predicate belongs to P_S (describes states) or P_A (names actions), Section 2.
enum class PredicateKind { state, action };

/// A type of constants; a type may refine one or several supertypes (e.g. `door` < `object`,
/// `sub` < `cell`, `level`): the types form a directed acyclic graph.
struct Type {
  std::string name;
  /// The direct supertypes, in the order they were given (empty for a root type).
  std::vector<TypeId> supertypes;
};

/// A constant of C (an object of the environment) with its most specific type.
struct Constant {
  std::string name;
  TypeId type;
};

/// A predicate symbol p/n of P_S or P_A with the types of its n arguments.
struct Predicate {
  std::string name;
  PredicateKind kind;
  std::vector<TypeId> argument_types;

  std::size_t arity() const { return argument_types.size(); }
};

/// A ground atom p(c1, ..., cn): a predicate applied to constants.
struct Atom {
  PredicateId predicate = 0;
  std::vector<ConstantId> arguments;

  friend bool operator==(const Atom&, const Atom&) = default;
  friend auto operator<=>(const Atom&, const Atom&) = default;
};

/// The finite, typed relational vocabulary Sigma = C u P_S u P_A of Section 2, with every name
/// interned to a dense id. Types, constants and predicates each have their own name space.
///
/// The vocabulary only grows: a type is added with at most one supertype, which must exist, and may
/// gain further supertypes later (add_supertype), in any order as long as no cycle forms. The
/// constants of each type (including those of its subtypes, through any path, each once) are kept
/// in id order, so that the domain of a type is always available without a separate "freeze"
/// step, and its order does not depend on how the hierarchy was built.
class Vocabulary {
 public:
  Vocabulary();
  Vocabulary(const Vocabulary& other);
  Vocabulary(Vocabulary&& other) noexcept;
  Vocabulary& operator=(const Vocabulary& other);
  Vocabulary& operator=(Vocabulary&& other) noexcept;
  ~Vocabulary();

  /// Adds a type; throws VocabularyError on a duplicate name or an unknown supertype.
  TypeId add_type(std::string name, std::optional<TypeId> supertype = std::nullopt);
  /// Makes `supertype` a further direct supertype of `type` (both may have constants already):
  /// the constants of `type` join constants_of() of `supertype` and of its ancestors. A supertype
  /// given twice is kept once. Throws VocabularyError on an unknown id or when `supertype` is
  /// `type` or one of its subtypes (a cycle).
  void add_supertype(TypeId type, TypeId supertype);
  /// Adds a constant of `type`; throws VocabularyError on a duplicate name or an unknown type.
  ConstantId add_constant(std::string name, TypeId type);
  /// Adds a predicate; throws VocabularyError on a duplicate name or an unknown argument type.
  PredicateId add_predicate(std::string name, PredicateKind kind,
                            std::vector<TypeId> argument_types);

  std::size_t num_types() const { return types_.size(); }
  std::size_t num_constants() const { return constants_.size(); }
  std::size_t num_predicates() const { return predicates_.size(); }

  const Type& type(TypeId id) const { return types_.at(id); }
  const Constant& constant(ConstantId id) const { return constants_.at(id); }
  const Predicate& predicate(PredicateId id) const { return predicates_.at(id); }

  std::optional<TypeId> find_type(std::string_view name) const;
  std::optional<ConstantId> find_constant(std::string_view name) const;
  std::optional<PredicateId> find_predicate(std::string_view name) const;

  /// True when `type` is `ancestor` or one of its (transitive) subtypes, through any path.
  bool is_subtype(TypeId type, TypeId ancestor) const;
  /// `type` and all its (transitive) supertypes, in increasing id order.
  std::span<const TypeId> ancestors(TypeId type) const { return ancestors_.at(type); }
  /// The constants whose type is `type` or a subtype of it, in increasing id order.
  std::span<const ConstantId> constants_of(TypeId type) const { return members_.at(type); }
  /// Position of `constant` in constants_of(type), or nullopt when it is not of that type.
  std::optional<std::size_t> position_in(TypeId type, ConstantId constant) const;

  /// Throws VocabularyError unless `atom` names a predicate with the right arity and argument
  /// types.
  void check_atom(const Atom& atom) const;
  /// `p(c1,c2)` or `p` for a 0-ary predicate.
  std::string to_string(const Atom& atom) const;

 private:
  std::vector<Type> types_;
  std::vector<Constant> constants_;
  std::vector<Predicate> predicates_;
  std::vector<std::vector<ConstantId>> members_;  // per type, including subtypes' constants
  std::vector<std::vector<TypeId>> ancestors_;    // per type, itself included, sorted
  // Name -> id of the types, constants and predicates, behind a pointer so that this header needs
  // no hash map (it is part of every model's headers). Never null, except in a moved-from object.
  struct NameIndex;
  std::unique_ptr<NameIndex> index_;
  NameIndex& index();
};

}  // namespace rmdp::model
