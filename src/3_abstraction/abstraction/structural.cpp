#include "structural.hpp"

#include <algorithm>
#include <numeric>
#include <span>

#include "grounder.hpp"

namespace rmdp::abstraction::detail {
namespace {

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

}  // namespace

bool Structural::isomorphic(const Pattern& a, const Pattern& b) {
  if (a.num_atoms() != b.num_atoms() || a.num_vars() != b.num_vars()) return false;
  ++r_.tests;
  hom_.prepare(a, b, v_);
  return hom_.solve({}, map_, true);
}

bool Structural::equivalent(const Pattern& a, const Pattern& b) {
  ++r_.tests;
  hom_.prepare(a, b, v_);
  if (!hom_.solve({}, map_)) return false;
  hom_.prepare(b, a, v_);
  return hom_.solve({}, map_);
}

bool Structural::is_core(const Pattern& p) {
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

std::vector<std::vector<StateId>> Structural::run(const std::vector<Pattern>& sigmas,
                                                  const VerifyOptions& options) {
  core_ = abs_.settings().semantics == Semantics::core;
  const std::size_t k = sigmas.size();
  skey_.assign(k, {});
  strong_.clear();
  weak_.clear();
  for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
    skey_[sigma] = core_ ? weak_key(sigmas[sigma]) : strong_key(sigmas[sigma]);
    (core_ ? weak_ : strong_)[skey_[sigma]].push_back(sigma);
    if (core_) strong_[strong_key(sigmas[sigma])].push_back(sigma);
  }
  const std::vector<std::vector<StateId>> direct = direct_members(sigmas);
  const std::vector<std::vector<AbstractStateId>> same = same_sigmas(sigmas);
  std::vector<std::vector<StateId>> members(k);
  for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
    members[sigma] = direct[sigma];
    for (const AbstractStateId other : same[sigma])
      members[sigma].insert(members[sigma].end(), direct[other].begin(), direct[other].end());
  }
  if (!core_ && abs_.settings().substitution == Substitution::plain)
    add_quotient_members(sigmas, options, members);
  for (auto& m : members) {
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
  }
  return members;
}

// 1. Each state against its sigma (and, should that fail, against the sigmas of its bucket).
std::vector<std::vector<StateId>> Structural::direct_members(const std::vector<Pattern>& sigmas) {
  std::vector<std::vector<StateId>> direct(sigmas.size());
  std::vector<ConstantId> constant_of;
  Buckets& buckets = core_ ? weak_ : strong_;
  for (StateId s = 0; s < abs_.num_states(); ++s) {
    const Pattern a = abstract_atoms(index_.atoms(s), abs_.view(), v_, constant_of);
    const std::vector<std::uint32_t> key = core_ ? weak_key(a) : strong_key(a);
    const AbstractStateId mapped = abs_.sigma_of(s);
    auto test = [&](AbstractStateId sigma) {
      return core_ ? equivalent(a, sigmas[sigma]) : isomorphic(a, sigmas[sigma]);
    };
    if (key == skey_[mapped] && test(mapped)) {
      direct[mapped].push_back(s);
      continue;
    }
    if (const auto it = buckets.find(key); it != buckets.end())
      for (const AbstractStateId sigma : it->second)
        if (sigma != mapped && test(sigma)) direct[sigma].push_back(s);
  }
  return direct;
}

// 2. The sigmas pairwise: equal semantics means shared members. Cores are theta-equivalent
// exactly when isomorphic, so they are compared within the stronger buckets once each is
// checked to be a core; non-cores (a bug) against their whole weak bucket.
std::vector<std::vector<AbstractStateId>> Structural::same_sigmas(
    const std::vector<Pattern>& sigmas) {
  const std::size_t k = sigmas.size();
  std::vector<std::vector<AbstractStateId>> same(k);
  for (const auto& [key, bucket] : strong_)
    for (std::size_t i = 0; i < bucket.size(); ++i)
      for (std::size_t j = i + 1; j < bucket.size(); ++j)
        if (isomorphic(sigmas[bucket[i]], sigmas[bucket[j]])) {
          same[bucket[i]].push_back(bucket[j]);
          same[bucket[j]].push_back(bucket[i]);
        }
  if (!core_) return same;
  for (AbstractStateId sigma = 0; sigma < k; ++sigma) {
    if (is_core(sigmas[sigma])) continue;
    r_.not_cores.push_back(sigma);
    for (const AbstractStateId other : weak_[skey_[sigma]])
      if (other != sigma && equivalent(sigmas[sigma], sigmas[other])) {
        same[sigma].push_back(other);
        same[other].push_back(sigma);
      }
  }
  return same;
}

/// Product over types of the Bell numbers of sigma's variables of that type (saturating).
std::size_t Structural::quotient_count(const Pattern& p) {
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
void Structural::for_each_quotient(const Pattern& p, F&& f) {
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

// 3. Plain substitution, variant semantics: sigma·theta for a theta that merges variables is
// an injective grounding of a quotient of sigma.
void Structural::add_quotient_members(const std::vector<Pattern>& sigmas,
                                      const VerifyOptions& options,
                                      std::vector<std::vector<StateId>>& members) {
  const auto exact = exact_domains(v_);
  const std::vector<std::vector<StateId>> injective = members;
  std::vector<std::uint32_t> mark(abs_.num_states(), 0);
  for (AbstractStateId sigma = 0; sigma < sigmas.size(); ++sigma) {
    if (quotient_count(sigmas[sigma]) > options.max_quotients) {
      ++r_.matched_sigmas;
      members[sigma] = ground_one(sigmas[sigma], abs_, Substitution::plain, index_, exact, 0, mark,
                                  sigma + 1, nullptr, nullptr);
      continue;
    }
    for_each_quotient(sigmas[sigma], [&](const Pattern& q) {
      ++r_.quotients;
      const auto it = strong_.find(strong_key(q));
      if (it == strong_.end()) return;
      for (const AbstractStateId other : it->second)
        if (other != sigma && isomorphic(q, sigmas[other]))
          members[sigma].insert(members[sigma].end(), injective[other].begin(),
                                injective[other].end());
    });
  }
}

}  // namespace rmdp::abstraction::detail
