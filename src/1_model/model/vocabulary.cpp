#include "rmdp/1_model/model/vocabulary.hpp"

#include <algorithm>
#include <iterator>
#include <unordered_map>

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

struct Vocabulary::NameIndex {
  std::unordered_map<std::string, TypeId> types;
  std::unordered_map<std::string, ConstantId> constants;
  std::unordered_map<std::string, PredicateId> predicates;
};

Vocabulary::Vocabulary() : index_(std::make_unique<NameIndex>()) {}
Vocabulary::Vocabulary(const Vocabulary& other)
    : types_(other.types_),
      constants_(other.constants_),
      predicates_(other.predicates_),
      members_(other.members_),
      ancestors_(other.ancestors_),
      index_(std::make_unique<NameIndex>(other.index_ ? *other.index_ : NameIndex{})) {}
Vocabulary::Vocabulary(Vocabulary&& other) noexcept = default;
Vocabulary& Vocabulary::operator=(const Vocabulary& other) {
  if (this != &other) *this = Vocabulary(other);
  return *this;
}
Vocabulary& Vocabulary::operator=(Vocabulary&& other) noexcept = default;
Vocabulary::~Vocabulary() = default;

Vocabulary::NameIndex& Vocabulary::index() {
  if (!index_) index_ = std::make_unique<NameIndex>();  // a moved-from vocabulary, reused
  return *index_;
}

TypeId Vocabulary::add_type(std::string name, std::optional<TypeId> supertype) {
  if (name.empty()) throw VocabularyError("a type needs a non-empty name");
  if (index().types.contains(name)) throw VocabularyError("duplicate type '" + name + "'");
  if (supertype && *supertype >= types_.size())
    throw VocabularyError("type '" + name + "' names an unknown supertype id " +
                          std::to_string(*supertype));
  const auto id = static_cast<TypeId>(types_.size());
  index().types.emplace(name, id);
  types_.push_back({std::move(name), {}});
  members_.emplace_back();
  ancestors_.push_back({id});
  if (supertype) {
    types_.back().supertypes.push_back(*supertype);
    const std::vector<TypeId>& above = ancestors_[*supertype];
    ancestors_.back().insert(ancestors_.back().begin(), above.begin(), above.end());
  }
  return id;
}

void Vocabulary::add_supertype(TypeId type, TypeId supertype) {
  if (type >= types_.size() || supertype >= types_.size())
    throw VocabularyError("add_supertype: unknown type id " +
                          std::to_string(type >= types_.size() ? type : supertype));
  if (is_subtype(supertype, type))
    throw VocabularyError("making '" + types_[supertype].name + "' a supertype of '" +
                          types_[type].name + "' would form a cycle");
  std::vector<TypeId>& direct = types_[type].supertypes;
  if (std::find(direct.begin(), direct.end(), supertype) != direct.end()) return;
  direct.push_back(supertype);
  // Every subtype of `type` (itself included) gains the ancestors of `supertype`, and each of
  // those ancestors gains the constants of `type`; sorted unions keep both lists in id order.
  const std::vector<TypeId> above = ancestors_[supertype];
  for (TypeId t = 0; t < types_.size(); ++t) {
    if (!is_subtype(t, type)) continue;
    std::vector<TypeId> merged;
    std::set_union(ancestors_[t].begin(), ancestors_[t].end(), above.begin(), above.end(),
                   std::back_inserter(merged));
    ancestors_[t] = std::move(merged);
  }
  const std::vector<ConstantId> joining = members_[type];
  for (TypeId a : above) {
    std::vector<ConstantId> merged;
    std::set_union(members_[a].begin(), members_[a].end(), joining.begin(), joining.end(),
                   std::back_inserter(merged));
    members_[a] = std::move(merged);
  }
}

ConstantId Vocabulary::add_constant(std::string name, TypeId type) {
  if (name.empty()) throw VocabularyError("a constant needs a non-empty name");
  if (index().constants.contains(name)) throw VocabularyError("duplicate constant '" + name + "'");
  if (type >= types_.size())
    throw VocabularyError("constant '" + name + "' has an unknown type id " + std::to_string(type));
  const auto id = static_cast<ConstantId>(constants_.size());
  index().constants.emplace(name, id);
  constants_.push_back({std::move(name), type});
  for (TypeId t : ancestors_[type]) members_[t].push_back(id);
  return id;
}

PredicateId Vocabulary::add_predicate(std::string name, PredicateKind kind,
                                      std::vector<TypeId> argument_types) {
  if (name.empty()) throw VocabularyError("a predicate needs a non-empty name");
  if (index().predicates.contains(name))
    throw VocabularyError("duplicate predicate '" + name + "'");
  for (TypeId t : argument_types)
    if (t >= types_.size())
      throw VocabularyError("predicate '" + name + "' has an argument of unknown type id " +
                            std::to_string(t));
  const auto id = static_cast<PredicateId>(predicates_.size());
  index().predicates.emplace(name, id);
  predicates_.push_back({std::move(name), kind, std::move(argument_types)});
  return id;
}

std::optional<TypeId> Vocabulary::find_type(std::string_view name) const {
  return index_ ? find_in(index_->types, name) : std::nullopt;
}
std::optional<ConstantId> Vocabulary::find_constant(std::string_view name) const {
  return index_ ? find_in(index_->constants, name) : std::nullopt;
}
std::optional<PredicateId> Vocabulary::find_predicate(std::string_view name) const {
  return index_ ? find_in(index_->predicates, name) : std::nullopt;
}

bool Vocabulary::is_subtype(TypeId type, TypeId ancestor) const {
  const std::vector<TypeId>& above = ancestors_.at(type);
  return std::binary_search(above.begin(), above.end(), ancestor);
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
