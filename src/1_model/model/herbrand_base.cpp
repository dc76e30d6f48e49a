#include "rmdp/1_model/model/herbrand_base.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "rmdp/1_model/model/model_error.hpp"

namespace rmdp::model {

HerbrandBase::HerbrandBase(std::shared_ptr<const Vocabulary> vocabulary, PredicateKind kind)
    : vocabulary_(std::move(vocabulary)), kind_(kind) {
  if (!vocabulary_) throw std::invalid_argument("HerbrandBase needs a vocabulary");
  const Vocabulary& v = *vocabulary_;
  domains_.reserve(v.num_types());
  for (TypeId t = 0; t < v.num_types(); ++t) {
    auto m = v.constants_of(t);
    domains_.emplace_back(m.begin(), m.end());
  }
  offsets_.assign(v.num_predicates(), 0);
  counts_.assign(v.num_predicates(), 0);
  constexpr std::size_t limit = std::numeric_limits<AtomId>::max();
  for (PredicateId p = 0; p < v.num_predicates(); ++p) {
    const Predicate& pred = v.predicate(p);
    if (pred.kind != kind) continue;
    std::size_t n = 1;
    for (TypeId t : pred.argument_types) {
      const std::size_t d = domains_[t].size();
      if (d != 0 && n > limit / d)
        throw VocabularyError("the Herbrand base of '" + pred.name + "' exceeds 2^32 atoms");
      n *= d;
    }
    if (size_ + n > limit) throw VocabularyError("the Herbrand base exceeds 2^32 atoms");
    offsets_[p] = static_cast<AtomId>(size_);
    counts_[p] = n;
    if (n > 0) by_offset_.push_back(p);
    size_ += n;
  }
}

AtomId HerbrandBase::id(const Atom& atom) const {
  const Vocabulary& v = *vocabulary_;
  // An atom of this kind whose every argument is in its type's domain (as the base holds them) is
  // well-typed: the domains only grow, so that check_atom could not fail. Any other atom takes
  // the checked way below, which says what is wrong with it.
  if (atom.predicate < v.num_predicates()) {
    const Predicate& pred = v.predicate(atom.predicate);
    if (pred.kind == kind_ && atom.arguments.size() == pred.arity()) {
      std::size_t index = 0;
      std::size_t i = 0;
      for (; i < pred.arity(); ++i) {
        const auto& dom = domains_[pred.argument_types[i]];
        const ConstantId c = atom.arguments[i];
        std::size_t at = 0;
        // A type's constants are mostly declared together, so that their ids follow each other.
        if (!dom.empty() && c >= dom.front() && c - dom.front() < dom.size() &&
            dom[c - dom.front()] == c) {
          at = c - dom.front();
        } else {
          auto it = std::lower_bound(dom.begin(), dom.end(), c);
          if (it == dom.end() || *it != c) break;
          at = static_cast<std::size_t>(it - dom.begin());
        }
        index = index * dom.size() + at;
      }
      if (i == pred.arity()) return static_cast<AtomId>(offsets_[atom.predicate] + index);
    }
  }
  v.check_atom(atom);
  const Predicate& pred = v.predicate(atom.predicate);
  if (pred.kind != kind_)
    throw VocabularyError("'" + pred.name + "' is " +
                          (pred.kind == PredicateKind::state ? "a state" : "an action") +
                          " predicate, not in this Herbrand base");
  std::size_t index = 0;
  for (std::size_t i = 0; i < pred.arity(); ++i) {
    const auto& dom = domains_[pred.argument_types[i]];
    auto it = std::lower_bound(dom.begin(), dom.end(), atom.arguments[i]);
    if (it == dom.end() || *it != atom.arguments[i])
      throw VocabularyError("constant '" + v.constant(atom.arguments[i]).name +
                            "' was added after the Herbrand base was built");
    index = index * dom.size() + static_cast<std::size_t>(it - dom.begin());
  }
  return static_cast<AtomId>(offsets_[atom.predicate] + index);
}

PredicateId HerbrandBase::predicate_of(AtomId id) const {
  if (id >= size_)
    throw std::out_of_range("atom id " + std::to_string(id) + " outside the Herbrand base");
  auto it = std::upper_bound(by_offset_.begin(), by_offset_.end(), id,
                             [&](AtomId x, PredicateId p) { return x < offsets_[p]; });
  return *(it - 1);
}

Atom HerbrandBase::atom(AtomId id) const {
  const PredicateId p = predicate_of(id);
  const Predicate& pred = vocabulary_->predicate(p);
  Atom a{p, std::vector<ConstantId>(pred.arity())};
  std::size_t index = id - offsets_[p];
  for (std::size_t i = pred.arity(); i-- > 0;) {
    const auto& dom = domains_[pred.argument_types[i]];
    a.arguments[i] = dom[index % dom.size()];
    index /= dom.size();
  }
  return a;
}

std::size_t HerbrandBase::memory_bytes() const {
  std::size_t n = sizeof(*this) + offsets_.capacity() * sizeof(AtomId) +
                  counts_.capacity() * sizeof(std::size_t) +
                  by_offset_.capacity() * sizeof(PredicateId) +
                  domains_.capacity() * sizeof(std::vector<ConstantId>);
  for (const auto& d : domains_) n += d.capacity() * sizeof(ConstantId);
  return n;
}

std::string HerbrandBase::to_string(AtomId id) const {
  return vocabulary_->to_string(atom(id));
}

}  // namespace rmdp::model
