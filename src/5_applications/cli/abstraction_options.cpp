#include "abstraction_options.hpp"

#include <ostream>

namespace rmdp::cli {

void add_abstraction_options(CLI::App& command, AbstractionOptions& options) {
  command
      .add_option("--abstract-types", options.abstract_types,
                  "Types whose constants become variables (default: every type); comma separated")
      ->delimiter(',')
      ->each([&options](const std::string&) { options.abstract_types_given = true; });
  command
      .add_option("--leave-out", options.leave_out,
                  "State predicates left out of the description; comma separated")
      ->delimiter(',');
  command
      .add_option("--explore-by", options.explore_by,
                  "State predicates that group abstract states for the abstract actions they "
                  "explore (default: "
                  "each sigma explores what its members allow); comma separated")
      ->delimiter(',');
  command
      .add_option("--semantics", options.semantics,
                  "variant (the paper's) or core (θ-subsumption core)")
      ->check(CLI::IsMember({"variant", "core"}));
  command
      .add_option("--substitution", options.substitution,
                  "S_σ semantics for --verify and verification: plain (the paper's) or injective; "
                  "the abstraction map does not depend on it")
      ->check(CLI::IsMember({"plain", "injective"}));
  command
      .add_option("--action-variables", options.action_variables,
                  "fresh (abstract actions name their predicate, the paper's) or linked (arguments "
                  "seen in the "
                  "state take sigma's variables)")
      ->check(CLI::IsMember({"fresh", "linked"}));
}

abstraction::AbstractionSettings settings_of(const AbstractionOptions& options) {
  abstraction::AbstractionSettings s;
  if (options.abstract_types_given) s.abstracted_types = options.abstract_types;
  s.left_out_predicates = options.leave_out;
  s.explore_by = options.explore_by;
  s.semantics = abstraction::parse_semantics(options.semantics);
  s.substitution = abstraction::parse_substitution(options.substitution);
  s.action_variables = abstraction::parse_action_variables(options.action_variables);
  return s;
}

void report_abstraction_error(const abstraction::AbstractionError& error, std::ostream& err) {
  const std::string message = error.what();
  const char* flag = message.find("abstracted types") != std::string::npos ? "--abstract-types: "
                     : message.find("left out") != std::string::npos ||
                             message.find("left-out") != std::string::npos
                         ? "--leave-out: "
                     : message.find("explore-by") != std::string::npos ? "--explore-by: "
                     : message.find("action variables") != std::string::npos
                         ? "--action-variables: "
                         : "";
  err << "rmdp: error: " << flag << message << "\n";
}

}  // namespace rmdp::cli
