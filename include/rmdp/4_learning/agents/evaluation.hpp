#pragma once
// Exact values (Equation 1) of the policies the learners hold: the greedy concrete policy and the
// greedy abstract policy grounded as in Section 3.2.

#include "rmdp/1_model/model/tabular_rmdp.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/4_learning/eval/policy_evaluation.hpp"
#include "rmdp/4_learning/learn/q_function.hpp"

namespace rmdp::agents {

/// pi_c(s) = argmax_{a in A^s} Q(s, a), ties uniform, as a distribution over the model's pairs.
eval::PairDistribution greedy_distribution(const model::TabularRmdp& model,
                                           const learn::QFunction& q);

/// The greedy abstract policy of Q_ab grounded as in Section 3.2: in s, alpha uniform over the
/// maximisers of Q_ab(sigma(s), .) among the abstract actions of sigma, then a uniform over
/// A_alpha ∩ A^s, or uniform over A^s when that is empty (Section 5.1).
eval::PairDistribution grounded_abstract_distribution(const abstraction::Abstraction& abstraction,
                                                      const learn::QFunction& q_ab);

/// A past abstract policy followed greedily, as S2L-RL follows it without exploration: in s, alpha
/// uniform over the policy's greedy set for sigma(s), then grounded as above; uniform over A^s when
/// the policy does not know sigma(s). Throws std::invalid_argument when it is bound to another
/// abstraction.
eval::PairDistribution past_policy_distribution(const abstraction::Abstraction& abstraction,
                                                const PastPolicy& past);

/// V^pi = sum_s b0(s) V^pi(s) of Equation (1), by eval::PolicyEvaluator with its default settings
/// (a sparse LU up to 2000 states, an iterative solve within 1e-9 of V's scale above). The calling
/// thread keeps one evaluator, so the evaluations of a learner's policies reuse the LU's symbolic
/// analysis; the values are bit for bit those of eval::evaluate_policy.
double policy_value(const model::TabularRmdp& model, const eval::PairDistribution& pi);

/// The same V^pi with an evaluator bound to the model (eval::PolicyEvaluator(model)), which a
/// learner's loop keeps: it also answers a policy it has just evaluated without building its
/// system again. The same values bit for bit.
double policy_value(eval::PolicyEvaluator& evaluator, const eval::PairDistribution& pi);

}  // namespace rmdp::agents
