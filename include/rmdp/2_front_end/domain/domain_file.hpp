#pragma once
// A domain file of either front end read into the DSL's syntax tree: a `.rmdp` file by the DSL's
// parser, a PPDDL file (`.pddl`, `.ppddl`) by the PPDDL front end, which lowers it into the same
// tree. Everything after (checking, compilation, abstraction, learning, exports) is shared.

#include <cstddef>
#include <optional>
#include <string>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::domain {

/// What a PPDDL domain needs beside its own file: the problem may be in a file of its own, and
/// PPDDL states neither a discount nor a horizon. A `.rmdp` file states all three itself, so
/// setting any of them for one is an error (validate) rather than silently ignored.
struct PpddlInputs {
  /// The problem file; empty: the domain file holds the problem too (as the 2008 competition's
  /// files do).
  std::string problem_file;
  /// The problem's name, `(define (problem NAME) ...)`, when the problem's file holds several;
  /// empty: the file's only problem.
  std::string problem_name;
  /// The task's discount, in [0, 1); unset: the PPDDL front end's default.
  std::optional<double> discount;
  /// The task's horizon, at least 1; unset: the PPDDL front end's default.
  std::optional<std::size_t> horizon;

  bool empty() const {
    return problem_file.empty() && problem_name.empty() && !discount && !horizon;
  }
};

/// Whether `path` names a PPDDL file: its extension is `.pddl` or `.ppddl` (any case).
bool is_ppddl_file(const std::string& path);

/// Throws rmdp::SettingsError naming the first input that cannot be used with the domain file
/// `path`: "PpddlInputs::problem_file is only for a PPDDL domain (.pddl, .ppddl), not x.rmdp",
/// the same for problem_name, discount and horizon, "PpddlInputs::discount must be in [0, 1), got
/// 1", "PpddlInputs::horizon must be at least 1, got 0".
void validate(const PpddlInputs& inputs, const std::string& path);

/// The syntax tree of the domain file at `path`: dsl::parse_file for a `.rmdp` file (includes
/// spliced), ppddl::load with `inputs` for a PPDDL one. Throws what validate throws, then
/// dsl::SyntaxError and rmdp::Error as those do.
dsl::ast::File read_domain_file(const std::string& path, const PpddlInputs& inputs = {});

/// check(read_domain_file(path, inputs), task).
Domain load_domain(const std::string& path, const PpddlInputs& inputs,
                   const TaskAssignment& task = {});

}  // namespace rmdp::domain
