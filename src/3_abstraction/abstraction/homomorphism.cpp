#include "homomorphism.hpp"

#include <algorithm>

namespace rmdp::abstraction::detail {
namespace {

constexpr std::uint32_t none = HomSearch::unbound;

}  // namespace

void HomSearch::prepare(const Pattern& from, const Pattern& to, const model::Vocabulary& v) {
  from_ = &from;
  to_ = &to;
  const std::size_t nf = from.num_atoms();
  all_.clear();
  all_begin_.assign(1, 0);
  for (std::size_t a = 0; a < nf; ++a) {
    const auto fa = from.atom(a);
    for (std::size_t b = 0; b < to.num_atoms(); ++b) {
      if (to.predicate[b] != from.predicate[a]) continue;
      const auto tb = to.atom(b);
      bool ok = tb.size() == fa.size();
      for (std::size_t i = 0; ok && i < fa.size(); ++i) {
        if (!is_var(fa[i])) {
          ok = fa[i] == tb[i];
        } else {
          // A variable maps to a variable or a constant of exactly its type.
          const TypeId type = from.var_type[var_index(fa[i])];
          ok = is_var(tb[i]) ? to.var_type[var_index(tb[i])] == type
                             : v.constant(tb[i]).type == type;
          for (std::size_t j = 0; ok && j < i; ++j)
            if (fa[j] == fa[i]) ok = tb[j] == tb[i];
        }
      }
      if (ok) all_.push_back(static_cast<std::uint32_t>(b));
    }
    all_begin_.push_back(static_cast<std::uint32_t>(all_.size()));
  }
}

void HomSearch::order_atoms(const std::vector<std::uint32_t>& map) {
  const Pattern& from = *from_;
  const std::size_t nf = from.num_atoms();
  order_.clear();
  placed_.assign(nf, 0);
  bound_.assign(from.num_vars(), 0);
  for (std::size_t x = 0; x < from.num_vars(); ++x) bound_[x] = map[x] != none;
  for (std::size_t step = 0; step < nf; ++step) {
    std::size_t best = nf;
    long best_score = 0;
    for (std::size_t a = 0; a < nf; ++a) {
      if (placed_[a]) continue;
      long shared = 0;
      for (std::uint32_t t : from.atom(a)) shared += is_var(t) && bound_[var_index(t)];
      const long score =
          shared * 1'000'000 - static_cast<long>(cand_begin_[a + 1] - cand_begin_[a]);
      if (best == nf || score > best_score) {
        best = a;
        best_score = score;
      }
    }
    placed_[best] = 1;
    order_.push_back(static_cast<std::uint32_t>(best));
    for (std::uint32_t t : from.atom(best))
      if (is_var(t)) bound_[var_index(t)] = 1;
  }
}

bool HomSearch::solve(const std::vector<bool>& to_mask, std::vector<std::uint32_t>& map,
                      bool injective, const std::vector<std::uint32_t>* preset,
                      const std::vector<std::uint8_t>* blocked) {
  const Pattern& from = *from_;
  const Pattern& to = *to_;
  const std::size_t nf = from.num_atoms();
  map.assign(from.num_vars(), none);
  used_.assign(injective ? to.num_vars() : 0, 0);
  if (blocked && injective) std::copy(blocked->begin(), blocked->end(), used_.begin());
  if (preset) {
    // Preset variables are bound before the search and never on the trail, so backtracking keeps
    // them.
    for (std::size_t x = 0; x < from.num_vars(); ++x) {
      const std::uint32_t t = (*preset)[x];
      if (t == none) continue;
      if (injective) {
        if (!is_var(t) || used_[var_index(t)]) return false;
        used_[var_index(t)] = 1;
      }
      map[x] = t;
    }
  }
  cand_.clear();
  cand_begin_.assign(1, 0);
  for (std::size_t a = 0; a < nf; ++a) {
    for (std::uint32_t i = all_begin_[a]; i < all_begin_[a + 1]; ++i)
      if (to_mask.empty() || to_mask[all_[i]]) cand_.push_back(all_[i]);
    if (cand_.size() == cand_begin_.back()) return false;
    cand_begin_.push_back(static_cast<std::uint32_t>(cand_.size()));
  }
  if (nf == 0) return true;
  order_atoms(map);
  // Iterative backtracking: choice_[d] is the next candidate to try at depth d; marks_[d] the
  // trail length before depth d bound anything.
  trail_.clear();
  choice_.assign(nf, 0);
  marks_.assign(nf, 0);
  std::size_t depth = 0;
  choice_[0] = cand_begin_[order_[0]];
  for (;;) {
    const std::uint32_t a = order_[depth];
    while (trail_.size() > marks_[depth]) {
      if (injective) used_[var_index(map[trail_.back()])] = 0;
      map[trail_.back()] = none;
      trail_.pop_back();
    }
    if (choice_[depth] == cand_begin_[a + 1]) {
      if (depth == 0) return false;
      --depth;
      continue;
    }
    const auto fa = from.atom(a);
    const auto tb = to.atom(cand_[choice_[depth]++]);
    bool ok = true;
    for (std::size_t i = 0; ok && i < fa.size(); ++i) {
      if (!is_var(fa[i])) continue;
      std::uint32_t& m = map[var_index(fa[i])];
      if (m == none) {
        if (injective && (!is_var(tb[i]) || used_[var_index(tb[i])])) {
          ok = false;
          break;
        }
        m = tb[i];
        if (injective) used_[var_index(tb[i])] = 1;
        trail_.push_back(var_index(fa[i]));
      } else {
        ok = m == tb[i];
      }
    }
    if (!ok) continue;
    if (depth + 1 == nf) return true;
    ++depth;
    marks_[depth] = trail_.size();
    choice_[depth] = cand_begin_[order_[depth]];
  }
}

bool find_homomorphism(const Pattern& from, const Pattern& to, const std::vector<bool>& to_mask,
                       std::vector<std::uint32_t>& map, const model::Vocabulary& v) {
  thread_local HomSearch search;
  search.prepare(from, to, v);
  return search.solve(to_mask, map);
}

}  // namespace rmdp::abstraction::detail
