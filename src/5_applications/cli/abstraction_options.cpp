#include "abstraction_options.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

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
  command.add_flag("--explore-all", options.explore_all,
                   "Every abstract state explores every abstract action of A_ab (the paper's "
                   "action sets, less --explore-except), not only those its members allow");
  command
      .add_option("--explore-except", options.explore_except,
                  "PRED:ACTION: abstract states with an atom of state predicate PRED do not "
                  "explore the abstract actions of action predicate ACTION; repeatable or comma "
                  "separated")
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            if (abstraction::explore_exclusion_from_string(text)) return {};
            return "must be PREDICATE:ACTION, got '" + text + "'";
          },
          "PRED:ACTION"));
  command
      .add_option("--semantics", options.semantics,
                  "variant (the paper's) or core (θ-subsumption core)")
      ->check(CLI::IsMember({"variant", "core"}));
  command
      .add_option("--substitution", options.substitution,
                  "S_σ semantics of the partition check: plain (the paper's) or injective; the "
                  "abstraction map does not depend on it")
      ->check(CLI::IsMember({"plain", "injective"}));
  command
      .add_option("--action-variables", options.action_variables,
                  "fresh (abstract actions name their predicate, the paper's) or linked (arguments "
                  "seen in the "
                  "state take sigma's variables)")
      ->check(CLI::IsMember({"fresh", "linked"}));
}

namespace {

// The flag's value, already checked against the names by its CLI::IsMember.
template <class T>
T value_of(const std::string& text, std::optional<T> (*from_name)(std::string_view),
           const char* flag) {
  const std::optional<T> value = from_name(text);
  if (!value) throw std::invalid_argument(std::string(flag) + ": unknown value '" + text + "'");
  return *value;
}

}  // namespace

abstraction::AbstractionSettings settings_of(const AbstractionOptions& options) {
  abstraction::AbstractionSettings s;
  if (options.abstract_types_given) s.abstracted_types = options.abstract_types;
  s.left_out_predicates = options.leave_out;
  s.explore_by = options.explore_by;
  s.explore_all = options.explore_all;
  for (const std::string& text : options.explore_except) {
    const auto exclusion = abstraction::explore_exclusion_from_string(text);
    if (!exclusion) throw std::invalid_argument("--explore-except: not PREDICATE:ACTION: " + text);
    s.explore_except.push_back(*exclusion);
  }
  s.semantics = value_of(options.semantics, abstraction::semantics_from_name, "--semantics");
  s.substitution =
      value_of(options.substitution, abstraction::substitution_from_name, "--substitution");
  s.action_variables = value_of(options.action_variables, abstraction::action_variables_from_name,
                                "--action-variables");
  return s;
}

}  // namespace rmdp::cli
