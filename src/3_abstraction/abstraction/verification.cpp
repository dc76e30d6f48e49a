// The partition check: S_sigma of every sigma from the semantics (by enumeration or by the
// structural method), tallied against the abstraction map, with the smallest counterexample.

#include "rmdp/3_abstraction/abstraction/verification.hpp"

#include <algorithm>
#include <optional>

#include "grounder.hpp"
#include "membership.hpp"
#include "pattern.hpp"
#include "rmdp/3_abstraction/abstraction/numbering.hpp"
#include "structural.hpp"

namespace rmdp::abstraction {
namespace {

using detail::Pattern;
using detail::saturated;

std::string print_theta(const AbstractState& sigma, const std::vector<ConstantId>& theta,
                        const model::Vocabulary& v) {
  std::string out = "{";
  for (std::size_t x = 0; x < theta.size() && x < sigma.num_variables(); ++x) {
    if (x) out += ", ";
    out += variable_name(x) + "/" + v.constant(theta[x]).name;
  }
  return out + "}";
}

// Enumerate under variant semantics unless the structural method is asked for; with the
// automatic method only when the substitutions of all sigmas total at most the options' bound.
bool use_enumeration(const std::vector<Pattern>& patterns, const PartitionReport& r,
                     const model::HerbrandBase& base,
                     const std::vector<std::vector<ConstantId>>& exact,
                     const VerifyOptions& options) {
  bool enumerate = r.semantics == Semantics::variant && options.method != VerifyMethod::structural;
  if (enumerate && options.method == VerifyMethod::automatic) {
    std::size_t total = 0;
    for (AbstractStateId sigma = 0;
         sigma < patterns.size() && total <= options.max_enumerated_substitutions; ++sigma) {
      const std::size_t c = detail::Grounder(patterns[sigma], base, exact, r.substitution).count();
      total = c > saturated - total ? saturated : total + c;
    }
    enumerate = total <= options.max_enumerated_substitutions;
  }
  return enumerate;
}

// How many S_sigma each state is in, and (when one) which.
struct Tally {
  std::vector<std::uint32_t> count;
  std::vector<AbstractStateId> only;
  std::vector<std::size_t> overlap_at;  // index into the report's overlaps
};

// Fills the report's empty, uncovered, misassigned and overlaps from its members.
Tally tally(const Abstraction& abs, PartitionReport& r) {
  const std::size_t n = abs.num_states(), k = abs.num_abstract_states();
  for (AbstractStateId sigma = 0; sigma < k; ++sigma)
    if (r.members[sigma].empty()) r.empty.push_back(sigma);
  Tally t{std::vector<std::uint32_t>(n, 0), std::vector<AbstractStateId>(n, 0),
          std::vector<std::size_t>(n, 0)};
  for (AbstractStateId sigma = 0; sigma < k; ++sigma)
    for (const StateId s : r.members[sigma]) {
      ++t.count[s];
      t.only[s] = sigma;
    }
  for (StateId s = 0; s < n; ++s) {
    if (t.count[s] == 0)
      r.uncovered.push_back(s);
    else if (t.count[s] == 1 && t.only[s] != abs.sigma_of(s))
      r.misassigned.push_back(s);
    else if (t.count[s] > 1) {
      t.overlap_at[s] = r.overlaps.size();
      r.overlaps.push_back({s, {}});
    }
  }
  if (!r.overlaps.empty())
    for (AbstractStateId sigma = 0; sigma < k; ++sigma)
      for (const StateId s : r.members[sigma])
        if (t.count[s] > 1) r.overlaps[t.overlap_at[s]].sigmas.push_back(sigma);
  return t;
}

// The smallest counterexample (empty when the partition holds).
std::string counterexample(const Abstraction& abs, const PartitionReport& r, const Tally& t,
                           const std::vector<Pattern>& patterns, detail::StateIndex& index) {
  const model::Vocabulary& v = abs.vocabulary();
  const model::HerbrandBase& base = abs.model().state_atoms();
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
    return sigma_label(sigma) + " = `" + abs.state_name(sigma) + "`";
  };
  auto witness = [&](AbstractStateId sigma, StateId s) {
    std::vector<ConstantId> theta;
    const bool ok =
        r.semantics == Semantics::core
            ? detail::match_core(patterns[sigma], index.atoms(s), abs.view(), v, theta)
            : detail::match_exactly(patterns[sigma], index.atoms(s), v, r.substitution, theta);
    return ok ? " by " + print_theta(abs.state(sigma), theta, v) : std::string();
  };
  std::optional<StateId> worst;
  bool is_overlap = false;
  for (const Overlap& o : r.overlaps)
    if (!worst || smaller(o.state, *worst)) worst = o.state, is_overlap = true;
  for (const StateId s : r.uncovered)
    if (!worst || smaller(s, *worst)) worst = s, is_overlap = false;
  if (worst && is_overlap) {
    const Overlap& o = r.overlaps[t.overlap_at[*worst]];
    std::string text =
        state_text(*worst) + " is in " + std::to_string(o.sigmas.size()) + " abstract states:";
    for (const AbstractStateId sigma : o.sigmas)
      text += "\n  " + sigma_text(sigma) + witness(sigma, *worst);
    return text + "\n  (the abstraction map puts it in " + sigma_label(abs.sigma_of(*worst)) + ")";
  }
  if (worst)
    return state_text(*worst) + " is in no abstract state (the abstraction map puts it in " +
           sigma_text(abs.sigma_of(*worst)) + ")";
  if (!r.misassigned.empty()) {
    const StateId s = *std::min_element(r.misassigned.begin(), r.misassigned.end(), smaller);
    return state_text(s) + " is only in " + sigma_text(t.only[s]) + witness(t.only[s], s) +
           ", but the abstraction map puts it in " + sigma_text(abs.sigma_of(s));
  }
  if (!r.empty.empty()) return sigma_text(r.empty.front()) + " grounds to no state of S";
  if (!r.not_cores.empty())
    return sigma_text(r.not_cores.front()) +
           " is not a core: it theta-subsumes a proper part of itself";
  return {};
}

}  // namespace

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
  const model::HerbrandBase& base = abs.model().state_atoms();
  const auto exact = detail::exact_domains(abs.vocabulary());
  detail::StateIndex index(abs);
  const std::size_t n = abs.num_states(), k = abs.num_abstract_states();
  std::vector<Pattern> patterns(k);
  for (AbstractStateId sigma = 0; sigma < k; ++sigma)
    patterns[sigma] = detail::to_pattern(abs.state(sigma));
  if (use_enumeration(patterns, r, base, exact, options)) {
    r.method = VerifyMethod::enumerate;
    std::vector<std::uint32_t> mark(n, 0);
    r.members.resize(k);
    for (AbstractStateId sigma = 0; sigma < k; ++sigma)
      r.members[sigma] =
          detail::ground_one(patterns[sigma], abs, r.substitution, index, exact, saturated, mark,
                             sigma + 1, &r.substitutions, &r.groundings_outside);
  } else {
    r.method = VerifyMethod::structural;
    r.members = detail::Structural(abs, index, r).run(patterns, options);
  }
  const Tally t = tally(abs, r);
  r.counterexample = counterexample(abs, r, t, patterns, index);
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
