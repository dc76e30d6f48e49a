// Canonical labelling of conjunctions with typed variables, and cores under theta-subsumption.
//
// The canonical form is the minimum, over the leaves of an individualisation-refinement search
// tree, of an injective encoding of the relabelled conjunction. Everything the search compares is
// derived from the ranks of names (NameOrder) and from the structure, never from ids, so the form
// is the same in every task of a domain. See docs/abstraction.md for the complexity bound.

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "pattern.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction::detail {
namespace {

constexpr std::uint32_t none = 0xFFFFFFFFu;

bool span_less(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}
bool span_equal(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

// Sorts the spans [begin[i], begin[i+1]) of `data` and writes their concatenation to `out`.
void sorted_concat(const std::vector<std::uint32_t>& data, const std::vector<std::uint32_t>& begin,
                   std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& out) {
  const std::size_t n = begin.size() - 1;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0u);
  auto piece = [&](std::uint32_t i) {
    return std::span<const std::uint32_t>(data.data() + begin[i], begin[i + 1] - begin[i]);
  };
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return span_less(piece(a), piece(b)); });
  for (std::uint32_t i : order) {
    const auto s = piece(i);
    out.insert(out.end(), s.begin(), s.end());
  }
}

}  // namespace

Pattern to_pattern(const AbstractState& state) {
  Pattern p;
  p.var_type = state.variable_types;
  std::vector<std::uint32_t> args;
  for (const AbstractAtom& a : state.atoms) {
    args.clear();
    for (const Term& t : a.arguments) {
      if (t.is_variable && t.index >= state.variable_types.size())
        throw std::invalid_argument("abstract state: variable index " + std::to_string(t.index) +
                                    " but only " + std::to_string(state.variable_types.size()) +
                                    " variable types");
      args.push_back(t.is_variable ? (var_bit | t.index) : t.index);
    }
    p.add_atom(a.predicate, args);
  }
  return p;
}

AbstractState to_state(const Pattern& p) {
  AbstractState s;
  s.variable_types = p.var_type;
  s.atoms.reserve(p.num_atoms());
  for (std::size_t i = 0; i < p.num_atoms(); ++i) {
    AbstractAtom a;
    a.predicate = p.predicate[i];
    for (std::uint32_t t : p.atom(i))
      a.arguments.push_back(is_var(t) ? Term::variable(var_index(t)) : Term::constant(t));
    s.atoms.push_back(std::move(a));
  }
  return s;
}

void normalise(Pattern& p) {
  const std::size_t n = p.num_atoms();
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    if (p.predicate[a] != p.predicate[b]) return p.predicate[a] < p.predicate[b];
    return span_less(p.atom(a), p.atom(b));
  };
  std::sort(idx.begin(), idx.end(), less);
  Pattern q;
  std::vector<std::uint32_t> remap(p.num_vars(), none);
  std::vector<std::uint32_t> args;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t a = idx[j];
    if (j > 0 && p.predicate[a] == p.predicate[idx[j - 1]] &&
        span_equal(p.atom(a), p.atom(idx[j - 1])))
      continue;
    append_renamed(q, p, a, remap, none, args);
  }
  p = std::move(q);
}

bool natural_less(std::string_view a, std::string_view b) {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && digit(a[i2])) ++i2;
      while (j2 < b.size() && digit(b[j2])) ++j2;
      std::string_view x = a.substr(i, i2 - i), y = b.substr(j, j2 - j);
      while (x.size() > 1 && x.front() == '0') x.remove_prefix(1);
      while (y.size() > 1 && y.front() == '0') y.remove_prefix(1);
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if ((i < a.size()) != (j < b.size())) return j < b.size();
  return a < b;  // equal up to leading zeros: bytewise
}

NameOrder::NameOrder(const model::Vocabulary& v) {
  auto ranks = [](std::size_t n, auto name_of) {
    std::vector<std::uint32_t> order(n), rank(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return natural_less(name_of(a), name_of(b));
    });
    for (std::size_t i = 0; i < n; ++i) rank[order[i]] = static_cast<std::uint32_t>(i);
    return rank;
  };
  predicate_rank = ranks(v.num_predicates(),
                         [&](std::uint32_t i) -> std::string_view { return v.predicate(i).name; });
  constant_rank = ranks(v.num_constants(),
                        [&](std::uint32_t i) -> std::string_view { return v.constant(i).name; });
  type_rank =
      ranks(v.num_types(), [&](std::uint32_t i) -> std::string_view { return v.type(i).name; });
}

Canonicalizer::Canonicalizer(const model::Vocabulary& vocabulary)
    : vocabulary_(&vocabulary), names_(vocabulary) {}

std::uint32_t Canonicalizer::code(std::uint32_t term,
                                  const std::vector<std::uint32_t>& colour) const {
  return is_var(term) ? colour[var_index(term)] : (var_bit | names_.constant_rank[term]);
}

void Canonicalizer::canonicalize(const Pattern& in, Pattern& out, std::vector<std::uint32_t>& key,
                                 bool normal) {
  p_ = in;
  if (!normal) normalise(p_);
  const std::size_t k = p_.num_vars();
  occ_begin_.assign(k + 1, 0);
  for (std::uint32_t t : p_.terms)
    if (is_var(t)) ++occ_begin_[var_index(t) + 1];
  for (std::size_t v = 0; v < k; ++v) occ_begin_[v + 1] += occ_begin_[v];
  occ_atom_.resize(occ_begin_[k]);
  occ_pos_.resize(occ_begin_[k]);
  {
    std::vector<std::uint32_t> fill(occ_begin_.begin(), occ_begin_.end() - 1);
    for (std::size_t a = 0; a < p_.num_atoms(); ++a) {
      const auto args = p_.atom(a);
      for (std::size_t i = 0; i < args.size(); ++i)
        if (is_var(args[i])) {
          const std::uint32_t slot = fill[var_index(args[i])]++;
          occ_atom_[slot] = static_cast<std::uint32_t>(a);
          occ_pos_[slot] = static_cast<std::uint32_t>(i);
        }
    }
  }
  have_best_ = false;
  branched_ = false;
  leaves_ = 0;
  twin_.assign(k * k, -1);
  identity_set_.clear();
  if (k == 0) {
    evaluate_leaf({});
  } else {
    initial_colours();
    search(colour0_);
  }
  // The best leaf: atoms in the order of their encoding, variables renamed by the labelling.
  const std::vector<std::uint32_t> order = best_order_;
  // Variables are then named in order of first appearance in that atom order (X, Y, Z, ... as
  // one reads the conjunction): still a function of the variant class alone.
  out.clear();
  renaming_.assign(k, none);
  std::vector<std::uint32_t> args;
  for (std::uint32_t a : order) {
    append_renamed(out, p_, a, renaming_, none, args);
  }
  key = best_key_;
}

void Canonicalizer::initial_colours() {
  const std::size_t k = p_.num_vars();
  sig_.clear();
  sig_begin_.assign(1, 0);
  for (std::size_t v = 0; v < k; ++v) {
    tuples_.clear();
    tuple_begin_.assign(1, 0);
    for (std::uint32_t o = occ_begin_[v]; o < occ_begin_[v + 1]; ++o) {
      const std::uint32_t a = occ_atom_[o], pos = occ_pos_[o];
      const bool intro =
          vocabulary_->predicate(p_.predicate[a]).argument_types[pos] == p_.var_type[v];
      tuples_.push_back(intro ? 0 : 1);
      tuples_.push_back(names_.predicate_rank[p_.predicate[a]]);
      tuples_.push_back(pos);
      tuple_begin_.push_back(static_cast<std::uint32_t>(tuples_.size()));
    }
    sorted_concat(tuples_, tuple_begin_, tuple_order_, sig_);
    // The end marker sorts after every tuple: of two variables whose occurrences share a prefix,
    // the one with more comes first (`seeDoor(Y) ∧ appGoal(Y) ∧ seeDoor(Z)`).
    sig_.push_back(none);
    sig_.push_back(names_.type_rank[p_.var_type[v]]);
    sig_begin_.push_back(static_cast<std::uint32_t>(sig_.size()));
  }
  order_.resize(k);
  std::iota(order_.begin(), order_.end(), 0u);
  auto sig = [&](std::uint32_t v) {
    return std::span<const std::uint32_t>(sig_.data() + sig_begin_[v],
                                          sig_begin_[v + 1] - sig_begin_[v]);
  };
  std::sort(order_.begin(), order_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return span_less(sig(a), sig(b)); });
  colour0_.assign(k, 0);
  std::uint32_t start = 0;
  for (std::size_t i = 0; i < k; ++i) {
    if (i > 0 && !span_equal(sig(order_[i]), sig(order_[i - 1])))
      start = static_cast<std::uint32_t>(i);
    colour0_[order_[i]] = start;
  }
}

void Canonicalizer::refine(std::vector<std::uint32_t>& colour) {
  const std::size_t k = colour.size();
  auto count_cells = [&](const std::vector<std::uint32_t>& c) {
    // Colours are cell starts; a start s is used iff some variable has colour s.
    new_colour_.assign(k, 0);
    std::size_t cells = 0;
    for (std::uint32_t x : c) cells += new_colour_[x]++ == 0;
    return cells;
  };
  std::size_t cells = count_cells(colour);
  auto sig = [&](std::uint32_t v) {
    return std::span<const std::uint32_t>(sig_.data() + sig_begin_[v],
                                          sig_begin_[v + 1] - sig_begin_[v]);
  };
  while (cells < k) {
    sig_.clear();
    sig_begin_.assign(1, 0);
    for (std::size_t v = 0; v < k; ++v) {
      tuples_.clear();
      tuple_begin_.assign(1, 0);
      for (std::uint32_t o = occ_begin_[v]; o < occ_begin_[v + 1]; ++o) {
        const std::uint32_t a = occ_atom_[o];
        tuples_.push_back(names_.predicate_rank[p_.predicate[a]]);
        tuples_.push_back(occ_pos_[o]);
        for (std::uint32_t t : p_.atom(a)) tuples_.push_back(code(t, colour));
        tuple_begin_.push_back(static_cast<std::uint32_t>(tuples_.size()));
      }
      sig_.push_back(colour[v]);
      sorted_concat(tuples_, tuple_begin_, tuple_order_, sig_);
      sig_begin_.push_back(static_cast<std::uint32_t>(sig_.size()));
    }
    order_.resize(k);
    std::iota(order_.begin(), order_.end(), 0u);
    std::sort(order_.begin(), order_.end(),
              [&](std::uint32_t a, std::uint32_t b) { return span_less(sig(a), sig(b)); });
    std::vector<std::uint32_t>& next = next_colour_;
    next.resize(k);
    std::uint32_t start = 0;
    std::size_t next_cells = 0;
    for (std::size_t i = 0; i < k; ++i) {
      if (i == 0 || !span_equal(sig(order_[i]), sig(order_[i - 1]))) {
        start = static_cast<std::uint32_t>(i);
        ++next_cells;
      }
      next[order_[i]] = start;
    }
    colour.swap(next);
    if (next_cells == cells) break;
    cells = next_cells;
  }
}

void Canonicalizer::search(std::vector<std::uint32_t> colour) {
  refine(colour);
  const std::size_t k = colour.size();
  std::vector<std::uint32_t> size(k, 0);
  for (std::uint32_t c : colour) ++size[c];
  std::uint32_t cell = none;
  for (std::uint32_t c = 0; c < k; ++c)
    if (size[c] > 1) {
      cell = c;
      break;
    }
  if (cell == none) {
    evaluate_leaf(colour);
    return;
  }
  branched_ = true;
  std::vector<std::uint32_t> members;
  for (std::uint32_t v = 0; v < k; ++v)
    if (colour[v] == cell) members.push_back(v);
  std::vector<std::uint32_t> tried;
  for (std::uint32_t v : members) {
    // A transposition of two variables of one cell that maps the conjunction onto itself is an
    // automorphism fixing the ordered partition: both subtrees give the same minimum.
    if (std::any_of(tried.begin(), tried.end(), [&](std::uint32_t u) { return twins(u, v); }))
      continue;
    std::vector<std::uint32_t> next = colour;
    for (std::uint32_t w : members) next[w] = w == v ? cell : cell + 1;
    search(std::move(next));
    tried.push_back(v);
  }
}

void Canonicalizer::evaluate_leaf(const std::vector<std::uint32_t>& label) {
  if (++leaves_ > max_leaves)
    throw AbstractionError("canonical form: more than " + std::to_string(max_leaves) +
                           " leaves in the symmetry search of a conjunction with " +
                           std::to_string(p_.num_vars()) + " variables; abstract fewer types");
  const std::size_t m = p_.num_atoms(), k = p_.num_vars();
  std::vector<std::uint32_t>& akeys = tuples_;
  std::vector<std::uint32_t>& abegin = tuple_begin_;
  akeys.clear();
  abegin.assign(1, 0);
  for (std::size_t a = 0; a < m; ++a) {
    const auto args = p_.atom(a);
    std::uint32_t minvar = none;
    for (std::uint32_t t : args)
      if (is_var(t)) minvar = std::min(minvar, label[var_index(t)]);
    std::uint32_t intro = 0;
    if (minvar != none)
      for (std::size_t i = 0; i < args.size(); ++i)
        if (is_var(args[i]) && label[var_index(args[i])] == minvar) {
          intro = vocabulary_->predicate(p_.predicate[a]).argument_types[i] ==
                          p_.var_type[var_index(args[i])]
                      ? 0
                      : 1;
          break;
        }
    akeys.push_back(minvar);
    akeys.push_back(intro);
    akeys.push_back(names_.predicate_rank[p_.predicate[a]]);
    for (std::uint32_t t : args) akeys.push_back(code(t, label));
    abegin.push_back(static_cast<std::uint32_t>(akeys.size()));
  }
  key_.clear();
  key_.push_back(static_cast<std::uint32_t>(m));
  key_.push_back(static_cast<std::uint32_t>(k));
  sorted_concat(akeys, abegin, tuple_order_, key_);
  const std::size_t types_at = key_.size();
  key_.resize(types_at + k);
  for (std::size_t v = 0; v < k; ++v) key_[types_at + label[v]] = names_.type_rank[p_.var_type[v]];
  if (!have_best_ || key_ < best_key_) {
    best_key_ = key_;
    best_label_ = label;
    best_order_ = tuple_order_;
    have_best_ = true;
  }
}

void Canonicalizer::atom_set(const std::vector<std::uint32_t>& perm,
                             std::vector<std::uint32_t>& out) {
  std::vector<std::uint32_t> data, begin{0}, order;
  for (std::size_t a = 0; a < p_.num_atoms(); ++a) {
    data.push_back(p_.predicate[a]);
    for (std::uint32_t t : p_.atom(a))
      data.push_back(is_var(t) ? (var_bit | perm[var_index(t)]) : t);
    begin.push_back(static_cast<std::uint32_t>(data.size()));
  }
  out.clear();
  sorted_concat(data, begin, order, out);
}

bool Canonicalizer::twins(std::uint32_t u, std::uint32_t v) {
  const std::size_t k = p_.num_vars();
  std::int8_t& known = twin_[u * k + v];
  if (known >= 0) return known == 1;
  std::vector<std::uint32_t> perm(k);
  std::iota(perm.begin(), perm.end(), 0u);
  if (identity_set_.empty()) atom_set(perm, identity_set_);
  std::swap(perm[u], perm[v]);
  atom_set(perm, scratch_set_);
  known = scratch_set_ == identity_set_ ? 1 : 0;
  twin_[v * k + u] = known;
  return known == 1;
}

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
  // Order: atoms sharing the most already bound variables, then fewest candidates.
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

void Canonicalizer::reduce_to_core(const Pattern& in, Pattern& out) {
  Pattern c = in;
  normalise(c);
  std::vector<bool> mask;
  std::vector<std::uint32_t> map, args;
  for (bool reduced = true; reduced;) {
    reduced = false;
    bool prepared = false;
    for (std::uint32_t x = 0; x < c.num_vars() && !reduced; ++x) {
      mask.assign(c.num_atoms(), true);
      for (std::size_t a = 0; a < c.num_atoms(); ++a)
        for (std::uint32_t t : c.atom(a))
          if (t == (var_bit | x)) mask[a] = false;
      // Cheap necessary condition: every atom with x needs an atom of its predicate without x.
      bool possible = true;
      for (std::size_t a = 0; possible && a < c.num_atoms(); ++a) {
        if (mask[a]) continue;
        possible = false;
        for (std::size_t b = 0; !possible && b < c.num_atoms(); ++b)
          possible = mask[b] && c.predicate[b] == c.predicate[a];
      }
      if (!possible) continue;
      if (!prepared) {
        hom_.prepare(c, c, *vocabulary_);
        prepared = true;
      }
      if (!hom_.solve(mask, map)) continue;
      Pattern image;
      image.var_type = c.var_type;
      for (std::size_t a = 0; a < c.num_atoms(); ++a) {
        args.clear();
        for (std::uint32_t t : c.atom(a)) args.push_back(is_var(t) ? map[var_index(t)] : t);
        image.add_atom(c.predicate[a], args);
      }
      normalise(image);
      c = std::move(image);
      reduced = true;
    }
  }
  out = std::move(c);
}

}  // namespace rmdp::abstraction::detail
