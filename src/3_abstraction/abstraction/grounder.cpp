#include "grounder.hpp"

namespace rmdp::abstraction::detail {

std::vector<std::vector<ConstantId>> exact_domains(const model::Vocabulary& v) {
  std::vector<std::vector<ConstantId>> exact(v.num_types());
  for (ConstantId c = 0; c < v.num_constants(); ++c) exact[v.constant(c).type].push_back(c);
  return exact;
}

Grounder::Grounder(const Pattern& sigma, const model::HerbrandBase& base,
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

std::size_t Grounder::count() const {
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

}  // namespace rmdp::abstraction::detail
