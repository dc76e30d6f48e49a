// PPDDL errors: syntax errors with the DSL's form (file:line:col, source line, caret), what the
// fragment does not support (named), and lowering errors; the golden files of diagnostics/.

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"
#include "support/golden_files.hpp"

namespace fs = std::filesystem;
using rmdp::ppddl::load;
using rmdp::ppddl::lower_text;
namespace ast = rmdp::dsl::ast;

namespace {

const char* const problem = "(define (problem p) (:domain d) (:init) (:goal (a)))";

std::string error_of(const std::string& domain, const std::string& problem_text = problem) {
  try {
    lower_text(domain, "d.pddl", problem_text, "p.pddl");
  } catch (const rmdp::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("every diagnostic of diagnostics/<case>.input is diagnostics/<case>.expect",
          "[ppddl][diagnostics]") {
  // Each case is one file holding the domain and the problem, read with load() as the command
  // line reads it; the expected text is what() of the error.
  rmdp::test::check_golden_files(fs::path(RMDP_SOURCE_DIR) / "tests/2_front_end/ppddl/diagnostics",
                                 [](const fs::path& input) {
                                   try {
                                     load(input, {});
                                   } catch (const rmdp::Error& e) {
                                     return std::string(e.what()) + "\n";
                                   }
                                   return std::string("no error\n");
                                 });
}

TEST_CASE("a syntax error is a dsl::SyntaxError with its location and bare message",
          "[ppddl][errors]") {
  try {
    lower_text("(define (domain d)\n  (:predicates (a))", "d.pddl", problem, "p.pddl");
    FAIL("no error");
  } catch (const rmdp::dsl::SyntaxError& e) {
    CHECK(e.location() == ast::SourceLocation{"d.pddl", 2, 20});
    CHECK(e.message() == "expected ')'");
  }
}

TEST_CASE("errors in the problem file name the problem file", "[ppddl][errors]") {
  CHECK(error_of("(define (domain d) (:predicates (a)) (:action x :effect (a)))",
                 "(define (problem p) (:domain d)\n  (:init (b)) (:goal (a)))") ==
        "p.pddl:2:11: error: unknown predicate 'b'\n    (:init (b)) (:goal (a)))\n            ^");
}

TEST_CASE("every unsupported requirement is named", "[ppddl][errors]") {
  for (const char* r :
       {":numeric-fluents", ":object-fluents", ":durative-actions", ":duration-inequalities",
        ":continuous-effects", ":derived-predicates", ":timed-initial-literals", ":preferences",
        ":constraints", ":non-deterministic", ":partial-observability"}) {
    INFO(r);
    CHECK(error_of(std::string("(define (domain d) (:requirements ") + r + "))") ==
          std::string("d.pddl:1:35: error: unsupported requirement '") + r +
              "'\n  (define (domain d) (:requirements " + r + "))\n" + std::string(36, ' ') + "^");
  }
}

TEST_CASE("every supported requirement is accepted", "[ppddl][errors]") {
  CHECK(error_of("(define (domain d) (:requirements :strips :typing :negative-preconditions "
                 ":equality :disjunctive-preconditions :existential-preconditions "
                 ":universal-preconditions :quantified-preconditions :conditional-effects "
                 ":probabilistic-effects :rewards :adl :fluents :action-costs)"
                 "(:predicates (a)) (:action x :effect (a)))") == "no error");
}

TEST_CASE("the domain and the problem must match and exist", "[ppddl][errors]") {
  CHECK(error_of("(define (domain d) (:predicates (a)))", "") ==
        "d.pddl holds no (define (problem NAME) ...)");
  CHECK(error_of(problem, "") == "d.pddl holds no (define (domain NAME) ...)");
  CHECK(error_of("(define (domain d) (:predicates (a)))",
                 "(define (problem p) (:init) (:goal (a)))") ==
        "p.pddl:1:1: error: the problem has no (:domain NAME)\n"
        "  (define (problem p) (:init) (:goal (a)))\n  ^");
}

TEST_CASE("files: unreadable ones are rmdp::Error, the texts are bounded", "[ppddl][errors]") {
  CHECK_THROWS_WITH(load("/nonexistent/d.pddl", {}), "cannot open file \"/nonexistent/d.pddl\"");
  CHECK_THROWS_WITH(load("/dev/zero", {}), "file \"/dev/zero\" is not a regular file");
  CHECK_THROWS_WITH(load(fs::path(RMDP_SOURCE_DIR) / "tests", {}),
                    Catch::Matchers::Contains("is not a regular file"));
  const std::string big(rmdp::ppddl::max_input_bytes + 1, ' ');
  CHECK_THROWS_WITH(lower_text(big, "d.pddl", "", ""),
                    "the PPDDL texts together are larger than 64 MiB");
}

TEST_CASE("nesting is bounded: the limit is fine, one more is an error", "[ppddl][errors]") {
  // The define list, the action and the precondition's conjunctions: max_nesting lists in all.
  const std::size_t depth = rmdp::ppddl::max_nesting - 2;
  const std::string ok = "(define (domain d) (:predicates (a)) (:action x :precondition " +
                         std::string(depth, '(') + std::string(depth, ')') + " :effect (a)))";
  CHECK_THROWS_WITH(lower_text(ok, "d.pddl", "", ""),
                    Catch::Matchers::Contains("1:64: error: expected a predicate"));
  const std::string deep = "(define (domain d) (:action x :precondition " +
                           std::string(depth + 1, '(') + std::string(depth + 1, ')') + "))";
  CHECK_THROWS_WITH(lower_text(deep, "d.pddl", "", ""),
                    Catch::Matchers::Contains("parentheses nested deeper than 64"));
}
