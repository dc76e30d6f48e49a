#pragma once
// The PPDDL front end: a domain and a problem in PPDDL (the IPPC-2006 fragment) read and lowered
// into the DSL's syntax tree, so that checking, compilation, abstraction and learning are the
// DSL's. docs/ppddl.md describes the fragment and every lowering decision.
//
// Errors have the DSL's form (rmdp/2_front_end/dsl/parser.hpp): a dsl::SyntaxError whose what()
// is "FILE:LINE:COLUMN: error: MESSAGE", the source line and a caret under the offending token.
// MESSAGE is "expected WHAT" for a syntax error, "unsupported requirement ':durative-actions'" or
// "unsupported construct '...'" for what the fragment leaves out, and otherwise names the problem
// (an unknown predicate, a name collision after lowering, probabilities above one, ...).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::ppddl {

/// The parentheses one PPDDL text may nest; deeper input is an error at the offending '('
/// ("parentheses nested deeper than 64"), so that no input can exhaust the stack.
inline constexpr std::size_t max_nesting = 64;

/// The bytes of the domain and problem texts together.
inline constexpr std::size_t max_input_bytes = std::size_t{64} << 20;

/// What PPDDL does not state: the discount, the horizon, and which problem of a file to take.
struct LoweringSettings {
  std::optional<double> discount;      ///< unset: 0.95
  std::optional<std::size_t> horizon;  ///< unset: 100
  /// Which (define (problem NAME) ...) to lower when the problem file holds several (compared
  /// case-insensitively); empty: the file's only problem.
  std::string problem;
};

/// The discount and horizon used when LoweringSettings leaves them unset.
inline constexpr double default_discount = 0.95;
inline constexpr std::size_t default_horizon = 100;

/// Parses the domain file and the problem file (problem empty: the domain file holds both) and
/// lowers them into the DSL's AST, locations in the .pddl files. Throws dsl::SyntaxError (same
/// format, caret) for syntax errors and unsupported requirements/constructs (naming them), and
/// rmdp::Error for unreadable files.
dsl::ast::File load(const std::filesystem::path& domain, const std::filesystem::path& problem,
                    const LoweringSettings& settings = {});

/// The same from texts (tests, fuzzing); an empty problem_text: the domain text holds both.
dsl::ast::File lower_text(std::string_view domain_text, const std::string& domain_name,
                          std::string_view problem_text, const std::string& problem_name,
                          const LoweringSettings& settings = {});

}  // namespace rmdp::ppddl
