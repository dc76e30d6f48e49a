#include "membership.hpp"

#include <algorithm>
#include <limits>

#include "grounder.hpp"
#include "homomorphism.hpp"

namespace rmdp::abstraction::detail {
namespace {

/// Decoded described atoms of a state.
std::vector<model::Atom> decode(std::span<const AtomId> ids, const model::HerbrandBase& base) {
  std::vector<model::Atom> atoms;
  atoms.reserve(ids.size());
  for (const AtomId id : ids) atoms.push_back(base.atom(id));
  return atoms;
}

/// Bucket key of a description: its predicates and its atoms without abstracted constants.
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

}  // namespace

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

const std::vector<StateId>* StateIndex::by_description(const std::vector<std::uint32_t>& ids) {
  if (descriptions_.empty() && abs_.num_states() > 0) {
    for (StateId s = 0; s < abs_.num_states(); ++s) {
      const auto d = abs_.description(s);
      descriptions_[std::vector<std::uint32_t>(d.begin(), d.end())].push_back(s);
    }
  }
  const auto it = descriptions_.find(ids);
  return it == descriptions_.end() ? nullptr : &it->second;
}

const std::vector<StateId>& StateIndex::bucket(const std::vector<std::uint32_t>& key) {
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

const std::vector<model::Atom>& StateIndex::atoms(StateId s) {
  if (decoded_.size() != abs_.num_states()) decoded_.resize(abs_.num_states());
  if (!decoded_[s]) decoded_[s] = decode(abs_.description(s), base_);
  return *decoded_[s];
}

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

}  // namespace rmdp::abstraction::detail
