// From a domain file to S2L-RL with transfer, as `rmdp learn` does it: load and compile two tasks
// of the navigation domain (other goals on the same map), abstract each, learn the first with
// S2L-RL and save its abstract policy, then reuse that policy on the second task and compare
// with learning it from scratch. docs/embedding.md shows this file; CTest runs it as
// example.transfer.
//
//   rmdp_transfer_example [DOMAIN_FILE [POLICY_FILE]]
//
// Exit status 0 when every step worked and the past policy was followed in some episodes of the
// second task, 1 otherwise.

#include <cstddef>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "rmdp/2_front_end/domain/load_task.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"
#include "rmdp/3_abstraction/abstraction/task.hpp"
#include "rmdp/4_learning/agents/past_policy.hpp"
#include "rmdp/5_applications/experiment/experiment.hpp"
#include "rmdp/5_applications/transfer/bind_past_policy.hpp"
#include "rmdp/5_applications/transfer/policy_file.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"

namespace {

/// The mean discounted return of the first `episodes` episodes over all runs.
double early_return(const rmdp::experiment::ExperimentResult& result, std::size_t episodes) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const rmdp::experiment::RunResult& run : result.runs)
    for (std::size_t e = 0; e < episodes && e < run.episodes.size(); ++e, ++n)
      sum += run.episodes[e].discounted_return;
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string domain_file = argc > 1 ? argv[1] : "domains/navigation.rmdp";
  const std::filesystem::path policy_file = argc > 2 ? argv[2] : "goal12_policy.json";
  try {
    // 1. Two tasks of one domain: its `parameter goal : cell = 4;` set to 12, then to 4. Each file
    //    is loaded and compiled in a confined child process (TaskSettings::confined), under the
    //    limits of the rmdp commands (5 s per Prolog query, 4 GiB).
    rmdp::domain::TaskSettings first_task;
    first_task.parameters = {{"goal", "12"}};
    const rmdp::domain::CompiledFile first = rmdp::domain::load_task(domain_file, first_task);
    rmdp::domain::TaskSettings second_task;
    second_task.parameters = {{"goal", "4"}};
    const rmdp::domain::CompiledFile second = rmdp::domain::load_task(domain_file, second_task);

    // 2. The abstraction of each task (Section 3.1), over its observed predicates. It keeps a
    //    reference to the task, which must outlive it.
    const rmdp::abstraction::Abstraction first_abstraction =
        rmdp::abstraction::abstract_task(first.task);
    const rmdp::abstraction::Abstraction second_abstraction =
        rmdp::abstraction::abstract_task(second.task);
    std::cout << "|S| = " << first_abstraction.num_states()
              << ", |S_ab| = " << first_abstraction.num_abstract_states() << "\n";

    // 3. S2L-RL (Algorithm 4) on the first task. The defaults are the paper's: mu = 0.05,
    //    lambda = 0.9, epsilon = 0.2, delta_tau = 0.05, the task's discount (0.95), tau0 = 0
    //    without past policies and 10 with them, episodes of at most the task's horizon.
    rmdp::experiment::ExperimentSettings settings;
    settings.algorithm = rmdp::experiment::Algorithm::s2l;
    settings.episodes = 200;
    settings.runs = 3;
    settings.seed = 7;
    const rmdp::experiment::ExperimentResult learned =
        rmdp::experiment::run_experiment(first_abstraction, settings);

    // 4. Its abstract policy, greedy in the learned Q_ab of run 0, saved as a policy file.
    rmdp::transfer::save_policy_file(
        rmdp::transfer::make_policy_record(first_abstraction, learned.runs[0].abstract_q,
                                           first.task.domain_name, first.task.parameters),
        policy_file);

    // 5. The second task with the saved policy as a past policy (bound to the second task's
    //    abstract states by name), and from scratch for comparison.
    const std::vector<std::filesystem::path> files{policy_file};
    const std::vector<rmdp::agents::PastPolicy> past =
        rmdp::transfer::load_past_policies(files, second_abstraction, second.task.domain_name);
    const rmdp::experiment::ExperimentResult reused =
        rmdp::experiment::run_experiment(second_abstraction, settings, past);
    const rmdp::experiment::ExperimentResult scratch =
        rmdp::experiment::run_experiment(second_abstraction, settings);

    std::size_t past_followed = 0;
    for (const rmdp::experiment::RunResult& run : reused.runs)
      past_followed += run.policy_counts[2];
    std::cout << "goal 4, mean discounted return of episodes 1-20: " << early_return(reused, 20)
              << " reusing " << policy_file.string() << ", " << early_return(scratch, 20)
              << " from scratch; the past policy was followed in " << past_followed
              << " episodes\n";
    return past_followed > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "rmdp_transfer_example: " << e.what() << "\n";
    return 1;
  }
}
