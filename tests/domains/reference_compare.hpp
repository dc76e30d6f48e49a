#pragma once
// A PPDDL problem compiled through rmdp (rmdp::ppddl::load, domain::check, domain::compile) and
// its comparison with a reference model built in the test (reference_mdp.hpp).

#include <cstddef>
#include <filesystem>

#include "reference_mdp.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::test {

struct CompiledProblem {
  domain::Domain domain;
  domain::CompiledTask task;
};

/// Loads the PPDDL domain and problem files (problem empty: the domain file holds both), checks
/// and compiles them in this process.
CompiledProblem compile_ppddl(const std::filesystem::path& domain_file,
                              const std::filesystem::path& problem_file = {});

/// The compiled model equals the reference, which the test fails (CHECK) otherwise: the same
/// number of states and a bijection on their fluent atoms; in each state the same goal flag, the
/// same ground actions and for each the same successors with the same probabilities and rewards
/// (1e-9); the same initial state and discount; V*(b0) (eval::value_iteration) and MAXPROB(b0)
/// (eval::max_goal_probability) within 1e-9.
void check_against_reference(const CompiledProblem& compiled, const ReferenceMdp& reference);

/// Whether this build compares a problem of `states` states. The sanitized build compares the
/// problems of at most 5,000 states, which take its code through every path the larger ones do;
/// there the largest ones (15,000 to 82,000 states) would take 20 to 45 s each, and the
/// unsanitized build compares them all.
constexpr bool compared_in_this_build(std::size_t states) {
#if defined(__SANITIZE_ADDRESS__)
  return states <= 5000;
#else
  (void)states;
  return true;
#endif
}

}  // namespace rmdp::test
