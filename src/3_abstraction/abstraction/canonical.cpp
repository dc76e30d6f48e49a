// Canonical labelling of conjunctions with typed variables.
//
// The canonical form is the minimum, over the leaves of an individualisation-refinement search
// tree, of an injective encoding of the relabelled conjunction. Everything the search compares is
// derived from the ranks of names (NameOrder) and from the structure, never from ids, so the form
// is the same in every task of a domain. See docs/abstraction.md for the complexity bound.

#include "canonical.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction::detail {
namespace {

constexpr std::uint32_t none = 0xFFFFFFFFu;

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

Canonicalizer::Canonicalizer(const model::Vocabulary& vocabulary)
    : vocabulary_(&vocabulary), names_(vocabulary) {}

std::uint32_t Canonicalizer::code(std::uint32_t term,
                                  const std::vector<std::uint32_t>& colour) const {
  return is_var(term) ? colour[var_index(term)] : (var_bit | names_.constant_rank[term]);
}

// occ_*: for each variable, the atoms and positions it occurs at (CSR).
void Canonicalizer::index_occurrences() {
  const std::size_t k = p_.num_vars();
  occ_begin_.assign(k + 1, 0);
  for (std::uint32_t t : p_.terms)
    if (is_var(t)) ++occ_begin_[var_index(t) + 1];
  for (std::size_t v = 0; v < k; ++v) occ_begin_[v + 1] += occ_begin_[v];
  occ_atom_.resize(occ_begin_[k]);
  occ_pos_.resize(occ_begin_[k]);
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

void Canonicalizer::canonicalize(const Pattern& in, Pattern& out, std::vector<std::uint32_t>& key,
                                 bool normal) {
  p_ = in;
  if (!normal) normalise(p_);
  const std::size_t k = p_.num_vars();
  index_occurrences();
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

}  // namespace rmdp::abstraction::detail
