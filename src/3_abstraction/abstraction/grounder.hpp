#pragma once
// Enumeration of the substitutions of one abstract state, producing sigma·theta as atom ids. Not
// installed: the public face is groundings.hpp.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "pattern.hpp"
#include "rmdp/0_base/base/ids.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/vocabulary.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction::detail {

/// The saturated value of a count.
inline constexpr std::size_t saturated = std::numeric_limits<std::size_t>::max();

/// Constants of exactly each type: the range of a variable of that type.
std::vector<std::vector<ConstantId>> exact_domains(const model::Vocabulary& v);

/// Enumerates the substitutions of one sigma and produces sigma·theta as sorted atom ids.
class Grounder {
 public:
  /// `exact`: exact_domains() of the base's vocabulary; kept by reference, as is `sigma`.
  Grounder(const Pattern& sigma, const model::HerbrandBase& base,
           const std::vector<std::vector<ConstantId>>& exact, Substitution substitution);

  /// Number of substitutions (saturating).
  std::size_t count() const;

  /// f(sorted atom ids of sigma·theta, theta as indices into each variable's domain).
  template <class F>
  void enumerate(F&& f) {
    const std::size_t k = domain_.size();
    for (const auto* d : domain_)
      if (d->empty()) return;
    std::vector<std::size_t> index(k, 0);
    std::vector<AtomId> ids(atoms_.size());
    for (;;) {
      bool ok = true;
      if (substitution_ == Substitution::injective)
        for (std::size_t x = 1; ok && x < k; ++x)
          for (std::size_t y = 0; ok && y < x; ++y)
            ok = !(index[x] == index[y] && sigma_.var_type[x] == sigma_.var_type[y]);
      if (ok) {
        for (std::size_t a = 0; a < atoms_.size(); ++a) {
          std::size_t id = atoms_[a].fixed;
          for (const Occurrence& o : atoms_[a].occurrences)
            id += contribution_[o.at + index[o.variable]];
          ids[a] = static_cast<AtomId>(id);
        }
        sorted_ = ids;
        std::sort(sorted_.begin(), sorted_.end());
        sorted_.erase(std::unique(sorted_.begin(), sorted_.end()), sorted_.end());
        f(sorted_, index);
      }
      std::size_t x = k;
      while (x > 0) {
        --x;
        if (++index[x] < domain_[x]->size()) break;
        index[x] = 0;
        if (x == 0) return;
      }
      if (k == 0) return;
    }
  }

  ConstantId constant(std::size_t x, std::size_t i) const { return (*domain_[x])[i]; }

 private:
  struct Occurrence {
    std::uint32_t variable;
    std::size_t at;  // into contribution_, one entry per constant of the variable's domain
  };
  struct Atom {
    std::size_t fixed;
    std::vector<Occurrence> occurrences;
  };
  const Pattern& sigma_;
  Substitution substitution_;
  std::vector<const std::vector<ConstantId>*> domain_;
  std::vector<Atom> atoms_;
  std::vector<std::size_t> contribution_;
  std::vector<AtomId> sorted_;
};

}  // namespace rmdp::abstraction::detail
