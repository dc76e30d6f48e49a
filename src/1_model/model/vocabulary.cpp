#include "rmdp/1_model/model/vocabulary.hpp"

#include <algorithm>

#include "rmdp/1_model/model/model_error.hpp"

namespace rmdp::model {
namespace {

template <class Index>
std::optional<std::uint32_t> find_in(const Index& index, std::string_view name) {
  auto it = index.find(std::string(name));
  if (it == index.end()) return std::nullopt;
  return it->second;
}

}  // namespace

TypeId Vocabulary::add_type(std::string name, std::optional<TypeId> supertype) {
  if (name.empty()) throw VocabularyError("a type needs a non-empty name");
  if (type_index_.contains(name)) throw VocabularyError("duplicate type '" + name + "'");
  if (supertype && *supertype >= types_.size())
    throw VocabularyError("type '" + name + "' names an unknown supertype id " +
                          std::to_string(*supertype));
  const auto id = static_cast<TypeId>(types_.size());
  type_index_.emplace(name, id);
  types_.push_back({std::move(name), supertype});
  members_.emplace_back();
  return id;
}

ConstantId Vocabulary::add_constant(std::string name, TypeId type) {
  if (name.empty()) throw VocabularyError("a constant needs a non-empty name");
  if (constant_index_.contains(name)) throw VocabularyError("duplicate constant '" + name + "'");
  if (type >= types_.size())
    throw VocabularyError("constant '" + name + "' has an unknown type id " + std::to_string(type));
  const auto id = static_cast<ConstantId>(constants_.size());
  constant_index_.emplace(name, id);
  constants_.push_back({std::move(name), type});
  for (std::optional<TypeId> t = type; t; t = types_[*t].supertype) members_[*t].push_back(id);
  return id;
}

PredicateId Vocabulary::add_predicate(std::string name, PredicateKind kind,
                                      std::vector<TypeId> argument_types) {
  if (name.empty()) throw VocabularyError("a predicate needs a non-empty name");
  if (predicate_index_.contains(name)) throw VocabularyError("duplicate predicate '" + name + "'");
  for (TypeId t : argument_types)
    if (t >= types_.size())
      throw VocabularyError("predicate '" + name + "' has an argument of unknown type id " +
                            std::to_string(t));
  const auto id = static_cast<PredicateId>(predicates_.size());
  predicate_index_.emplace(name, id);
  predicates_.push_back({std::move(name), kind, std::move(argument_types)});
  return id;
}

std::optional<TypeId> Vocabulary::find_type(std::string_view name) const {
  return find_in(type_index_, name);
}
std::optional<ConstantId> Vocabulary::find_constant(std::string_view name) const {
  return find_in(constant_index_, name);
}
std::optional<PredicateId> Vocabulary::find_predicate(std::string_view name) const {
  return find_in(predicate_index_, name);
}

bool Vocabulary::is_subtype(TypeId type, TypeId ancestor) const {
  for (std::optional<TypeId> t = type; t; t = types_.at(*t).supertype)
    if (*t == ancestor) return true;
  return false;
}

std::optional<std::size_t> Vocabulary::position_in(TypeId type, ConstantId constant) const {
  const auto& m = members_.at(type);
  auto it = std::lower_bound(m.begin(), m.end(), constant);
  if (it == m.end() || *it != constant) return std::nullopt;
  return static_cast<std::size_t>(it - m.begin());
}

void Vocabulary::check_atom(const Atom& atom) const {
  if (atom.predicate >= predicates_.size())
    throw VocabularyError("unknown predicate id " + std::to_string(atom.predicate));
  const Predicate& p = predicates_[atom.predicate];
  if (atom.arguments.size() != p.arity())
    throw VocabularyError("predicate '" + p.name + "' has arity " + std::to_string(p.arity()) +
                          ", given " + std::to_string(atom.arguments.size()) + " arguments");
  for (std::size_t i = 0; i < p.arity(); ++i) {
    const ConstantId c = atom.arguments[i];
    if (c >= constants_.size())
      throw VocabularyError("unknown constant id " + std::to_string(c) + " in '" + p.name + "'");
    if (!is_subtype(constants_[c].type, p.argument_types[i]))
      throw VocabularyError("argument " + std::to_string(i + 1) + " of '" + p.name +
                            "' must be of type '" + types_[p.argument_types[i]].name + "', but '" +
                            constants_[c].name + "' is of type '" +
                            types_[constants_[c].type].name + "'");
  }
}

std::string Vocabulary::to_string(const Atom& atom) const {
  std::string out = predicates_.at(atom.predicate).name;
  if (atom.arguments.empty()) return out;
  out += '(';
  for (std::size_t i = 0; i < atom.arguments.size(); ++i) {
    if (i) out += ',';
    out += constants_.at(atom.arguments[i]).name;
  }
  out += ')';
  return out;
}

}  // namespace rmdp::model
