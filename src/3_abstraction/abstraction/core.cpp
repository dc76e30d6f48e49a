// Cores by folding: a variable whose atoms map, by an endomorphism, into the atoms without it is
// folded away, until no variable can be.

#include "core.hpp"

#include <vector>

namespace rmdp::abstraction::detail {

void CoreReducer::reduce(const Pattern& in, Pattern& out) {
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
