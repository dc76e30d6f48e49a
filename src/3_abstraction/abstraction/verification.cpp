// S_sigma from the semantics of Section 3 (grounding by substitution, closed world over the
// described predicates) and the partition check against the abstraction map.
//
// Section 3 defines S_sigma through the ground states satisfying B. rmdp evaluates B once, when a
// domain is compiled through the Prolog knowledge base (the compiled states are exactly the states
// reachable from b0 that satisfy B), so the groundings are looked up among the compiled states in
// C++ instead of being re-derived through Prolog here.

#include "rmdp/3_abstraction/abstraction/verification.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "pattern.hpp"

namespace rmdp::abstraction {
namespace {

using detail::is_var;
using detail::Pattern;
using detail::var_bit;
using detail::var_index;

using detail::KeyHash;
template <class V>
using KeyMap = std::unordered_map<std::vector<std::uint32_t>, V, KeyHash>;

constexpr std::size_t saturated = std::numeric_limits<std::size_t>::max();

/// Constants of exactly each type: the range of a variable of that type.
std::vector<std::vector<ConstantId>> exact_domains(const model::Vocabulary& v) {
  std::vector<std::vector<ConstantId>> exact(v.num_types());
  for (ConstantId c = 0; c < v.num_constants(); ++c) exact[v.constant(c).type].push_back(c);
  return exact;
}

/// Enumerates the substitutions of one sigma and produces sigma·theta as sorted atom ids.
class Grounder {
 public:
  Grounder(const Pattern& sigma, const model::HerbrandBase& base,
           const std::vector<std::vector<ConstantId>>& exact, Substitution substitution)
      : sigma_(sigma), substitution_(substitution) {
    const model::Vocabulary& v = base.vocabulary();
    const std::size_t k = sigma.num_vars();
    domain_.resize(k);
    for (std::size_t x = 0; x < k; ++x) domain_[x] = &exact[sigma.var_type[x]];
    for (std::size_t a = 0; a < sigma.num_atoms(); ++a) {
      const model::Predicate& p = v.predicate(sigma.predicate[a]);
      const auto args = sigma.atom(a);
      std::vector<std::size_t> stride(args.size(), 1);
      for (std::size_t i = args.size(); i-- > 1;)
        stride[i - 1] = stride[i] * v.constants_of(p.argument_types[i]).size();
      std::size_t fixed = base.offset(sigma.predicate[a]);
      Atom atom{fixed, {}};
      for (std::size_t i = 0; i < args.size(); ++i) {
        const TypeId declared = p.argument_types[i];
        if (!is_var(args[i])) {
          atom.fixed += *v.position_in(declared, args[i]) * stride[i];
          continue;
        }
        const std::uint32_t x = var_index(args[i]);
        Occurrence o{x, contribution_.size()};
        for (const ConstantId c : *domain_[x])
          contribution_.push_back(*v.position_in(declared, c) * stride[i]);
        atom.occurrences.push_back(o);
      }
      atoms_.push_back(std::move(atom));
    }
  }

  /// Number of substitutions (saturating).
  std::size_t count() const {
    std::size_t n = 1;
    for (std::size_t x = 0; x < domain_.size(); ++x) {
      std::size_t d = domain_[x]->size();
      if (substitution_ == Substitution::injective)
        for (std::size_t y = 0; y < x; ++y) d -= d > 0 && sigma_.var_type[y] == sigma_.var_type[x];
      if (d == 0) return 0;
      if (n > saturated / d) return saturated;
      n *= d;
    }
    return n;
  }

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

/// Decoded described atoms of a state.
std::vector<model::Atom> decode(std::span<const AtomId> ids, const model::HerbrandBase& base) {
  std::vector<model::Atom> atoms;
  atoms.reserve(ids.size());
  for (const AtomId id : ids) atoms.push_back(base.atom(id));
  return atoms;
}

/// theta with sigma·theta = atoms exactly (variant semantics); theta[x] = constant.
bool match_exactly(const Pattern& sigma, const std::vector<model::Atom>& atoms,
                   const model::Vocabulary& v, Substitution substitution,
                   std::vector<ConstantId>& theta) {
  constexpr ConstantId unset = std::numeric_limits<ConstantId>::max();
  if (substitution == Substitution::injective ? sigma.num_atoms() != atoms.size()
                                              : sigma.num_atoms() < atoms.size())
    return false;
  theta.assign(sigma.num_vars(), unset);
  std::vector<std::size_t> hits(atoms.size(), 0);
  std::size_t covered = 0;
  std::vector<std::uint32_t> trail;
  auto extend = [&](auto& self, std::size_t a) -> bool {
    if (a == sigma.num_atoms()) return covered == atoms.size();
    const auto args = sigma.atom(a);
    for (std::size_t b = 0; b < atoms.size(); ++b) {
      if (atoms[b].predicate != sigma.predicate[a]) continue;
      const std::size_t mark = trail.size();
      bool ok = true;
      for (std::size_t i = 0; ok && i < args.size(); ++i) {
        const ConstantId c = atoms[b].arguments[i];
        if (!is_var(args[i])) {
          ok = args[i] == c;
          continue;
        }
        ConstantId& t = theta[var_index(args[i])];
        if (t != unset) {
          ok = t == c;
        } else if (v.constant(c).type != sigma.var_type[var_index(args[i])]) {
          ok = false;
        } else if (substitution == Substitution::injective &&
                   std::find(theta.begin(), theta.end(), c) != theta.end()) {
          ok = false;
        } else {
          t = c;
          trail.push_back(var_index(args[i]));
        }
      }
      if (ok) {
        covered += hits[b]++ == 0;
        if (self(self, a + 1)) return true;
        covered -= --hits[b] == 0;
      }
      while (trail.size() > mark) {
        theta[trail.back()] = unset;
        trail.pop_back();
      }
    }
    return false;
  };
  return extend(extend, 0);
}

/// The abstraction of a ground description as a pattern, with the constant of each variable.
Pattern abstract_atoms(const std::vector<model::Atom>& atoms, const DescriptionView& view,
                       const model::Vocabulary& v, std::vector<ConstantId>& constant_of) {
  Pattern p;
  constant_of.clear();
  std::unordered_map<ConstantId, std::uint32_t> var;
  std::vector<std::uint32_t> args;
  for (const model::Atom& a : atoms) {
    args.clear();
    for (const ConstantId c : a.arguments) {
      if (!view.abstracted_constant[c]) {
        args.push_back(c);
        continue;
      }
      auto [it, fresh] = var.emplace(c, static_cast<std::uint32_t>(constant_of.size()));
      if (fresh) {
        constant_of.push_back(c);
        p.var_type.push_back(v.constant(c).type);
      }
      args.push_back(var_bit | it->second);
    }
    p.add_atom(a.predicate, args);
  }
  return p;
}

/// Hom-equivalence (core semantics): theta with sigma·theta ⊆ atoms, and a map back.
bool match_core(const Pattern& sigma, const std::vector<model::Atom>& atoms,
                const DescriptionView& view, const model::Vocabulary& v,
                std::vector<ConstantId>& theta) {
  std::vector<ConstantId> constant_of;
  const Pattern a = abstract_atoms(atoms, view, v, constant_of);
  std::vector<std::uint32_t> forward, backward;
  if (!detail::find_homomorphism(sigma, a, {}, forward, v)) return false;
  if (!detail::find_homomorphism(a, sigma, {}, backward, v)) return false;
  theta.resize(sigma.num_vars());
  for (std::size_t x = 0; x < sigma.num_vars(); ++x)
    theta[x] = is_var(forward[x]) ? constant_of[var_index(forward[x])] : forward[x];
  return true;
}

/// Bucket key of a description: its predicates and its atoms without abstracted constants. Every
/// grounding of sigma (and, under core semantics, every theta-equivalent description) shares it.
std::vector<std::uint32_t> bucket_key(const std::vector<PredicateId>& predicates,
                                      std::vector<AtomId> ground) {
  std::vector<std::uint32_t> key(predicates.begin(), predicates.end());
  std::sort(key.begin(), key.end());
  key.erase(std::unique(key.begin(), key.end()), key.end());
  key.push_back(0xFFFFFFFFu);
  std::sort(ground.begin(), ground.end());
  ground.erase(std::unique(ground.begin(), ground.end()), ground.end());
  key.insert(key.end(), ground.begin(), ground.end());
  return key;
}

std::vector<std::uint32_t> sigma_bucket(const Pattern& sigma, const model::HerbrandBase& base) {
  std::vector<AtomId> ground;
  for (std::size_t a = 0; a < sigma.num_atoms(); ++a) {
    const auto args = sigma.atom(a);
    if (std::any_of(args.begin(), args.end(), is_var)) continue;
    ground.push_back(base.id(
        model::Atom{sigma.predicate[a], std::vector<ConstantId>(args.begin(), args.end())}));
  }
  return bucket_key(sigma.predicate, std::move(ground));
}

/// Everything the verifier needs about the abstraction's states, built once.
class StateIndex {
 public:
  explicit StateIndex(const Abstraction& abs) : abs_(abs), base_(abs.model().state_atoms()) {}

  const std::vector<StateId>* by_description(const std::vector<AtomId>& ids) {
    if (descriptions_.empty() && abs_.num_states() > 0) {
      for (StateId s = 0; s < abs_.num_states(); ++s) {
        const auto d = abs_.description(s);
        descriptions_[std::vector<std::uint32_t>(d.begin(), d.end())].push_back(s);
      }
    }
    const auto it = descriptions_.find(ids);
    return it == descriptions_.end() ? nullptr : &it->second;
  }

  const std::vector<StateId>& bucket(const std::vector<std::uint32_t>& key) {
    if (!bucketed_) {
      bucketed_ = true;
      std::vector<PredicateId> predicates;
      std::vector<AtomId> ground;
      for (StateId s = 0; s < abs_.num_states(); ++s) {
        predicates.clear();
        ground.clear();
        for (const AtomId id : abs_.description(s)) {
          const model::Atom a = base_.atom(id);
          predicates.push_back(a.predicate);
          if (std::none_of(a.arguments.begin(), a.arguments.end(),
                           [&](ConstantId c) { return abs_.view().abstracted_constant[c]; }))
            ground.push_back(id);
        }
        buckets_[bucket_key(predicates, ground)].push_back(s);
      }
    }
    static const std::vector<StateId> none;
    const auto it = buckets_.find(key);
    return it == buckets_.end() ? none : it->second;
  }

  const std::vector<model::Atom>& atoms(StateId s) {
    if (decoded_.size() != abs_.num_states()) decoded_.resize(abs_.num_states());
    if (!decoded_[s]) decoded_[s] = decode(abs_.description(s), base_);
    return *decoded_[s];
  }

 private:
  const Abstraction& abs_;
  const model::HerbrandBase& base_;
  KeyMap<std::vector<StateId>> descriptions_;
  KeyMap<std::vector<StateId>> buckets_;
  bool bucketed_ = false;
  std::vector<std::optional<std::vector<model::Atom>>> decoded_;
};

/// S_sigma of one sigma, by the semantics: enumeration of substitutions (variant) when there are
/// at most `max_enumerated`, else matching against the candidate states of its bucket.
std::vector<StateId> ground_one(const Pattern& sigma, const Abstraction& abs,
                                Substitution substitution, StateIndex& index,
                                const std::vector<std::vector<ConstantId>>& exact,
                                std::size_t max_enumerated, std::vector<std::uint32_t>& mark,
                                std::uint32_t stamp, std::size_t* substitutions,
                                std::size_t* outside) {
  std::vector<StateId> members;
  const model::HerbrandBase& base = abs.model().state_atoms();
  const model::Vocabulary& v = abs.vocabulary();
  std::vector<ConstantId> theta;
  if (abs.settings().semantics == Semantics::core) {
    for (const StateId s : index.bucket(sigma_bucket(sigma, base)))
      if (match_core(sigma, index.atoms(s), abs.view(), v, theta)) members.push_back(s);
    return members;
  }
  Grounder grounder(sigma, base, exact, substitution);
  if (grounder.count() <= max_enumerated) {
    std::vector<std::uint32_t> key;
    grounder.enumerate([&](const std::vector<AtomId>& ids, const std::vector<std::size_t>&) {
      if (substitutions) ++*substitutions;
      key.assign(ids.begin(), ids.end());
      const auto* states = index.by_description(key);
      if (!states) {
        if (outside) ++*outside;
        return;
      }
      for (const StateId s : *states)
        if (mark[s] != stamp) {
          mark[s] = stamp;
          members.push_back(s);
        }
    });
    std::sort(members.begin(), members.end());
    return members;
  }
  for (const StateId s : index.bucket(sigma_bucket(sigma, base)))
    if (match_exactly(sigma, index.atoms(s), v, substitution, theta)) members.push_back(s);
  return members;
}

// --- the structural method ----------------------------------------------------------------------

/// Invariants of a pattern that isomorphism preserves: predicate counts, variable counts per type,
/// the atoms without variables.
std::vector<std::uint32_t> strong_key(const Pattern& p) {
  std::vector<std::uint32_t> preds(p.predicate.begin(), p.predicate.end()),
      types(p.var_type.begin(), p.var_type.end());
  std::sort(preds.begin(), preds.end());
  std::sort(types.begin(), types.end());
  std::vector<std::uint32_t> key(preds);
  key.push_back(0xFFFFFFFFu);
  key.insert(key.end(), types.begin(), types.end());
  key.push_back(0xFFFFFFFFu);
  std::vector<std::uint32_t> ground, begin{0}, order;
  for (std::size_t a = 0; a < p.num_atoms(); ++a) {
    const auto args = p.atom(a);
    if (std::any_of(args.begin(), args.end(), is_var)) continue;
    ground.push_back(p.predicate[a]);
    ground.insert(ground.end(), args.begin(), args.end());
    begin.push_back(static_cast<std::uint32_t>(ground.size()));
  }
  order.resize(begin.size() - 1);
  std::iota(order.begin(), order.end(), 0u);
  auto piece = [&](std::uint32_t i) {
    return std::span<const std::uint32_t>(ground.data() + begin[i], begin[i + 1] - begin[i]);
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const auto x = piece(a), y = piece(b);
    return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end());
  });
  for (const std::uint32_t i : order) {
    const auto x = piece(i);
    key.insert(key.end(), x.begin(), x.end());
  }
  return key;
}

/// Invariants that theta-equivalence preserves: the set of predicates and the atoms without
/// variables.
std::vector<std::uint32_t> weak_key(const Pattern& p) {
  std::vector<std::uint32_t> key = strong_key(p);
  // Keep the predicate set (deduplicated) and the ground atoms; drop the counts.
  const auto first_sep = std::find(key.begin(), key.end(), 0xFFFFFFFFu);
  const auto second_sep = std::find(first_sep + 1, key.end(), 0xFFFFFFFFu);
  std::vector<std::uint32_t> preds(key.begin(), first_sep);
  preds.erase(std::unique(preds.begin(), preds.end()), preds.end());
  preds.push_back(0xFFFFFFFFu);
  preds.insert(preds.end(), second_sep + 1, key.end());
  return preds;
}

class Structural {
 public:
  Structural(const Abstraction& abs, StateIndex& index, PartitionReport& report)
      : abs_(abs), index_(index), r_(report), v_(abs.vocabulary()) {}

  bool isomorphic(const Pattern& a, const Pattern& b) {
    if (a.num_atoms() != b.num_atoms() || a.num_vars() != b.num_vars()) return false;
    ++r_.tests;
    hom_.prepare(a, b, v_);
    return hom_.solve({}, map_, true);
  }
  bool equivalent(const Pattern& a, const Pattern& b) {
    ++r_.tests;
    hom_.prepare(a, b, v_);
    if (!hom_.solve({}, map_)) return false;
    hom_.prepare(b, a, v_);
    return hom_.solve({}, map_);
  }
  bool is_core(const Pattern& p) {
    std::vector<bool> mask;
    hom_.prepare(p, p, v_);
    for (std::uint32_t x = 0; x < p.num_vars(); ++x) {
      mask.assign(p.num_atoms(), true);
      for (std::size_t a = 0; a < p.num_atoms(); ++a)
        for (const std::uint32_t t : p.atom(a))
          if (t == (var_bit | x)) mask[a] = false;
      ++r_.tests;
      if (hom_.solve(mask, map_)) return false;
    }
    return true;
  }

  std::vector<std::vector<StateId>> run(const std::vector<Pattern>& sigmas,
                                        const VerifyOptions& options) {
    const bool core = abs_.settings().semantics == Semantics::core;
    const std::size_t k = sigmas.size(), n = abs_.num_states();
    std::vector<std::vector<std::uint32_t>> skey(k);
    KeyMap<std::vector<AbstractStateId>> strong, weak;
    for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
      skey[sigma] = core ? weak_key(sigmas[sigma]) : strong_key(sigmas[sigma]);
      (core ? weak : strong)[skey[sigma]].push_back(sigma);
      if (core) strong[strong_key(sigmas[sigma])].push_back(sigma);
    }
    // 1. Each state against its sigma (and, should that fail, against the sigmas of its bucket).
    std::vector<std::vector<StateId>> direct(k);
    std::vector<ConstantId> constant_of;
    for (StateId s = 0; s < n; ++s) {
      const Pattern a = abstract_atoms(index_.atoms(s), abs_.view(), v_, constant_of);
      const std::vector<std::uint32_t> key = core ? weak_key(a) : strong_key(a);
      const AbstractStateId mapped = abs_.sigma_of(s);
      auto test = [&](AbstractStateId sigma) {
        return core ? equivalent(a, sigmas[sigma]) : isomorphic(a, sigmas[sigma]);
      };
      if (key == skey[mapped] && test(mapped)) {
        direct[mapped].push_back(s);
        continue;
      }
      if (const auto it = (core ? weak : strong).find(key); it != (core ? weak : strong).end())
        for (const AbstractStateId sigma : it->second)
          if (sigma != mapped && test(sigma)) direct[sigma].push_back(s);
    }
    // 2. The sigmas pairwise: equal semantics means shared members. Cores are theta-equivalent
    // exactly when isomorphic, so they are compared within the stronger buckets once each is
    // checked to be a core; non-cores (a bug) against their whole weak bucket.
    std::vector<std::vector<AbstractStateId>> same(k);
    for (const auto& [key, bucket] : strong)
      for (std::size_t i = 0; i < bucket.size(); ++i)
        for (std::size_t j = i + 1; j < bucket.size(); ++j)
          if (isomorphic(sigmas[bucket[i]], sigmas[bucket[j]])) {
            same[bucket[i]].push_back(bucket[j]);
            same[bucket[j]].push_back(bucket[i]);
          }
    if (core) {
      for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
        if (is_core(sigmas[sigma])) continue;
        r_.not_cores.push_back(sigma);
        for (const AbstractStateId other : weak[skey[sigma]])
          if (other != sigma && equivalent(sigmas[sigma], sigmas[other])) {
            same[sigma].push_back(other);
            same[other].push_back(sigma);
          }
      }
    }
    std::vector<std::vector<StateId>> members(k);
    for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
      members[sigma] = direct[sigma];
      for (const AbstractStateId other : same[sigma])
        members[sigma].insert(members[sigma].end(), direct[other].begin(), direct[other].end());
    }
    // 3. Plain substitution, variant semantics: sigma·theta for a theta that merges variables is
    // an injective grounding of a quotient of sigma.
    if (!core && abs_.settings().substitution == Substitution::plain) {
      const auto exact = exact_domains(v_);
      const std::vector<std::vector<StateId>> injective = members;
      std::vector<std::uint32_t> mark(n, 0);
      for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
        if (quotient_count(sigmas[sigma]) > options.max_quotients) {
          ++r_.matched_sigmas;
          members[sigma] = ground_one(sigmas[sigma], abs_, Substitution::plain, index_, exact, 0,
                                      mark, sigma + 1, nullptr, nullptr);
          continue;
        }
        for_each_quotient(sigmas[sigma], [&](const Pattern& q) {
          ++r_.quotients;
          const auto it = strong.find(strong_key(q));
          if (it == strong.end()) return;
          for (const AbstractStateId other : it->second)
            if (other != sigma && isomorphic(q, sigmas[other]))
              members[sigma].insert(members[sigma].end(), injective[other].begin(),
                                    injective[other].end());
        });
      }
    }
    for (auto& m : members) {
      std::sort(m.begin(), m.end());
      m.erase(std::unique(m.begin(), m.end()), m.end());
    }
    return members;
  }

 private:
  /// Product over types of the Bell numbers of sigma's variables of that type (saturating).
  static std::size_t quotient_count(const Pattern& p) {
    std::vector<TypeId> types(p.var_type);
    std::sort(types.begin(), types.end());
    std::size_t total = 1;
    for (std::size_t i = 0; i < types.size();) {
      std::size_t j = i;
      while (j < types.size() && types[j] == types[i]) ++j;
      // Bell number of j - i by the Bell triangle.
      const std::size_t m = j - i;
      std::vector<double> row{1.0};
      for (std::size_t r = 1; r < m; ++r) {
        std::vector<double> next{row.back()};
        for (const double x : row) next.push_back(next.back() + x);
        row = std::move(next);
      }
      const double bell = row.back();
      if (bell > 1e15 || static_cast<double>(total) * bell > 1e15) return saturated;
      total *= static_cast<std::size_t>(bell);
      i = j;
    }
    return total;
  }

  /// Calls f(q) for every proper quotient q of p: variables of one type merged, atoms made equal
  /// merged.
  template <class F>
  void for_each_quotient(const Pattern& p, F&& f) {
    const std::size_t k = p.num_vars();
    if (k < 2) return;
    // block[x]: the first variable of x's block. Variables merge only with earlier variables of
    // their type, so each set partition (within types) is produced once.
    std::vector<std::uint32_t> block(k, 0);
    auto emit = [&]() {
      bool identity = true;
      for (std::size_t x = 0; x < k; ++x) identity = identity && block[x] == x;
      if (identity) return;
      Pattern q;
      q.var_type.assign(k, 0);
      for (std::size_t x = 0; x < k; ++x) q.var_type[block[x]] = p.var_type[x];
      std::vector<std::uint32_t> args;
      for (std::size_t a = 0; a < p.num_atoms(); ++a) {
        args.clear();
        for (const std::uint32_t t : p.atom(a))
          args.push_back(is_var(t) ? (var_bit | block[var_index(t)]) : t);
        q.add_atom(p.predicate[a], args);
      }
      normalise(q);
      f(q);
    };
    // Depth-first over x = 0..k-1; block[x] ranges over the blocks of earlier same-type variables
    // (identified by their first variable) and x itself.
    auto rec = [&](auto& self, std::size_t x) -> void {
      if (x == k) {
        emit();
        return;
      }
      block[x] = static_cast<std::uint32_t>(x);
      self(self, x + 1);
      for (std::size_t y = 0; y < x; ++y)
        if (block[y] == y && p.var_type[y] == p.var_type[x]) {
          block[x] = static_cast<std::uint32_t>(y);
          self(self, x + 1);
        }
    };
    rec(rec, 0);
  }

  const Abstraction& abs_;
  StateIndex& index_;
  PartitionReport& r_;
  const model::Vocabulary& v_;
  detail::HomSearch hom_;
  std::vector<std::uint32_t> map_;
};

std::string print_theta(const AbstractState& sigma, const std::vector<ConstantId>& theta,
                        const model::Vocabulary& v) {
  std::string out = "{";
  for (std::size_t x = 0; x < theta.size() && x < sigma.num_variables(); ++x) {
    if (x) out += ", ";
    out += variable_name(x) + "/" + v.constant(theta[x]).name;
  }
  return out + "}";
}

}  // namespace

std::vector<model::StateDescription> ground_descriptions(const AbstractState& sigma,
                                                         const model::HerbrandBase& base,
                                                         Substitution substitution,
                                                         std::size_t limit) {
  const Pattern p = detail::to_pattern(sigma);
  const auto exact = exact_domains(base.vocabulary());
  Grounder g(p, base, exact, substitution);
  const std::size_t n = g.count();
  if (n > limit)
    throw AbstractionError("abstract state '" + to_string(sigma, base.vocabulary()) + "' has " +
                           (n == saturated ? std::string("too many") : std::to_string(n)) +
                           " substitutions (limit " + std::to_string(limit) + ")");
  std::vector<model::StateDescription> out;
  g.enumerate([&](const std::vector<AtomId>& ids, const std::vector<std::size_t>&) {
    out.emplace_back(std::span<const AtomId>(ids));
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string dnf(const AbstractState& sigma, const model::HerbrandBase& base,
                Substitution substitution, const std::vector<bool>& described) {
  const model::Vocabulary& v = base.vocabulary();
  const auto clauses = ground_descriptions(sigma, base, substitution);
  if (clauses.empty()) return "⊥";
  // Every atom of the described predicates, ordered by argument names, then predicate name.
  std::vector<AtomId> literals;
  for (PredicateId p = 0; p < v.num_predicates(); ++p) {
    if (v.predicate(p).kind != model::PredicateKind::state) continue;
    if (!described.empty() && (p >= described.size() || !described[p])) continue;
    for (std::size_t i = 0; i < base.count(p); ++i)
      literals.push_back(static_cast<AtomId>(base.offset(p) + i));
  }
  std::vector<model::Atom> atoms;
  for (const AtomId id : literals) atoms.push_back(base.atom(id));
  std::vector<std::size_t> order(literals.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& x = atoms[a].arguments;
    const auto& y = atoms[b].arguments;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
      if (x[i] != y[i]) return detail::natural_less(v.constant(x[i]).name, v.constant(y[i]).name);
    if (x.size() != y.size()) return x.size() < y.size();
    return detail::natural_less(v.predicate(atoms[a].predicate).name,
                                v.predicate(atoms[b].predicate).name);
  });
  std::string out;
  for (const model::StateDescription& clause : clauses) {
    if (!out.empty()) out += " ∨ ";
    out += "(";
    bool first = true;
    for (const std::size_t i : order) {
      if (!first) out += " ∧ ";
      first = false;
      if (!clause.contains(literals[i])) out += "¬";
      out += base.to_string(literals[i]);
    }
    out += ")";
  }
  return out;
}

std::vector<StateId> ground_states(const Abstraction& abstraction, const AbstractState& sigma,
                                   Substitution substitution) {
  const auto exact = exact_domains(abstraction.vocabulary());
  StateIndex index(abstraction);
  std::vector<std::uint32_t> mark(abstraction.num_states(), 0);
  return ground_one(detail::to_pattern(sigma), abstraction, substitution, index, exact, 1'000'000,
                    mark, 1, nullptr, nullptr);
}

const char* to_string(VerifyMethod method) {
  switch (method) {
    case VerifyMethod::automatic:
      return "automatic";
    case VerifyMethod::enumerate:
      return "enumerate";
    case VerifyMethod::structural:
      return "structural";
  }
  return "?";
}

PartitionReport verify_partition(const Abstraction& abs, const VerifyOptions& options) {
  PartitionReport r;
  r.semantics = abs.settings().semantics;
  r.substitution = abs.settings().substitution;
  const model::Vocabulary& v = abs.vocabulary();
  const model::HerbrandBase& base = abs.model().state_atoms();
  const auto exact = exact_domains(v);
  StateIndex index(abs);
  const std::size_t n = abs.num_states(), k = abs.num_abstract_states();
  std::vector<Pattern> patterns(k);
  for (AbstractStateId sigma = 0; sigma < k; ++sigma)
    patterns[sigma] = detail::to_pattern(abs.state(sigma));
  bool enumerate = r.semantics == Semantics::variant && options.method != VerifyMethod::structural;
  if (enumerate && options.method == VerifyMethod::automatic) {
    std::size_t total = 0;
    for (AbstractStateId sigma = 0; sigma < k && total <= options.max_enumerated_substitutions;
         ++sigma) {
      const std::size_t c = Grounder(patterns[sigma], base, exact, r.substitution).count();
      total = c > saturated - total ? saturated : total + c;
    }
    enumerate = total <= options.max_enumerated_substitutions;
  }
  if (enumerate) {
    r.method = VerifyMethod::enumerate;
    std::vector<std::uint32_t> mark(n, 0);
    r.members.resize(k);
    for (AbstractStateId sigma = 0; sigma < k; ++sigma)
      r.members[sigma] = ground_one(patterns[sigma], abs, r.substitution, index, exact, saturated,
                                    mark, sigma + 1, &r.substitutions, &r.groundings_outside);
  } else {
    r.method = VerifyMethod::structural;
    r.members = Structural(abs, index, r).run(patterns, options);
  }
  for (AbstractStateId sigma = 0; sigma < k; ++sigma)
    if (r.members[sigma].empty()) r.empty.push_back(sigma);
  std::vector<std::uint32_t> count(n, 0);
  std::vector<AbstractStateId> only(n, 0);
  for (AbstractStateId sigma = 0; sigma < k; ++sigma)
    for (const StateId s : r.members[sigma]) {
      ++count[s];
      only[s] = sigma;
    }
  std::vector<std::size_t> overlap_at(n, 0);
  for (StateId s = 0; s < n; ++s) {
    if (count[s] == 0)
      r.uncovered.push_back(s);
    else if (count[s] == 1 && only[s] != abs.sigma_of(s))
      r.misassigned.push_back(s);
    else if (count[s] > 1) {
      overlap_at[s] = r.overlaps.size();
      r.overlaps.push_back({s, {}});
    }
  }
  if (!r.overlaps.empty())
    for (AbstractStateId sigma = 0; sigma < k; ++sigma)
      for (const StateId s : r.members[sigma])
        if (count[s] > 1) r.overlaps[overlap_at[s]].sigmas.push_back(sigma);

  // The smallest counterexample.
  auto smaller = [&](StateId a, StateId b) {
    return abs.description(a).size() != abs.description(b).size()
               ? abs.description(a).size() < abs.description(b).size()
               : a < b;
  };
  auto state_text = [&](StateId s) {
    const auto d = abs.description(s);
    return "state " + std::to_string(s) + " `" +
           model::to_string(model::StateDescription(d), base) + "`";
  };
  auto sigma_text = [&](AbstractStateId sigma) {
    return "σ" + std::to_string(sigma) + " = `" + abs.state_name(sigma) + "`";
  };
  auto witness = [&](AbstractStateId sigma, StateId s) {
    std::vector<ConstantId> theta;
    const bool ok = r.semantics == Semantics::core
                        ? match_core(patterns[sigma], index.atoms(s), abs.view(), v, theta)
                        : match_exactly(patterns[sigma], index.atoms(s), v, r.substitution, theta);
    return ok ? " by " + print_theta(abs.state(sigma), theta, v) : std::string();
  };
  std::optional<StateId> worst;
  bool is_overlap = false;
  for (const Overlap& o : r.overlaps)
    if (!worst || smaller(o.state, *worst)) worst = o.state, is_overlap = true;
  for (const StateId s : r.uncovered)
    if (!worst || smaller(s, *worst)) worst = s, is_overlap = false;
  if (worst && is_overlap) {
    const Overlap& o = r.overlaps[overlap_at[*worst]];
    r.counterexample =
        state_text(*worst) + " is in " + std::to_string(o.sigmas.size()) + " abstract states:";
    for (const AbstractStateId sigma : o.sigmas)
      r.counterexample += "\n  " + sigma_text(sigma) + witness(sigma, *worst);
    r.counterexample +=
        "\n  (the abstraction map puts it in σ" + std::to_string(abs.sigma_of(*worst)) + ")";
  } else if (worst) {
    r.counterexample = state_text(*worst) +
                       " is in no abstract state (the abstraction map puts it in " +
                       sigma_text(abs.sigma_of(*worst)) + ")";
  } else if (!r.misassigned.empty()) {
    const StateId s = *std::min_element(r.misassigned.begin(), r.misassigned.end(), smaller);
    r.counterexample = state_text(s) + " is only in " + sigma_text(only[s]) + witness(only[s], s) +
                       ", but the abstraction map puts it in " + sigma_text(abs.sigma_of(s));
  } else if (!r.empty.empty()) {
    r.counterexample = sigma_text(r.empty.front()) + " grounds to no state of S";
  } else if (!r.not_cores.empty()) {
    r.counterexample = sigma_text(r.not_cores.front()) +
                       " is not a core: it theta-subsumes a proper part of itself";
  }
  return r;
}

std::string describe(const PartitionReport& r, const Abstraction& abs) {
  std::string out = "semantics: " + std::string(to_string(r.semantics)) +
                    ", substitution: " + to_string(r.substitution) + "\n";
  out += "|S| = " + std::to_string(abs.num_states()) +
         ", |S_ab| = " + std::to_string(abs.num_abstract_states()) +
         ", |A| = " + std::to_string(abs.num_actions()) +
         ", |A_ab| = " + std::to_string(abs.num_abstract_actions()) + "\n";
  if (r.method == VerifyMethod::enumerate)
    out += "method: enumerate; substitutions: " + std::to_string(r.substitutions) +
           " (groundings outside S: " + std::to_string(r.groundings_outside) + ")\n";
  else
    out += "method: structural; tests: " + std::to_string(r.tests) +
           ", quotients: " + std::to_string(r.quotients) +
           ", abstract states matched against states: " + std::to_string(r.matched_sigmas) + "\n";
  if (r.is_partition()) return out + "partition: yes\n";
  out += "partition: NO (" + std::to_string(r.overlaps.size()) +
         " states in several abstract states, " + std::to_string(r.uncovered.size()) +
         " in none, " + std::to_string(r.misassigned.size()) + " in another than the map's, " +
         std::to_string(r.empty.size()) + " empty abstract states" +
         (r.not_cores.empty() ? std::string()
                              : ", " + std::to_string(r.not_cores.size()) + " not cores") +
         ")\n";
  return out + "smallest counterexample: " + r.counterexample + "\n";
}

}  // namespace rmdp::abstraction
