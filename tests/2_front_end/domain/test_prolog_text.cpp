#include <catch2/catch.hpp>

#include <string>

#include "../../../src/2_front_end/domain/prolog_text.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "support/domain_text.hpp"

using namespace rmdp;
using rmdp::test::corridor_with;

namespace {

// "LINE:COLUMN: MESSAGE" of the first problem of `text` starting at line 3, column 5, or "".
std::string problem_of(const std::string& text,
                       std::size_t max_nesting = domain::max_prolog_nesting) {
  const auto problem = domain::scan_prolog_text({text, {"k.rmdp", 3, 5}}, max_nesting);
  if (!problem) return "";
  return std::to_string(problem->location.line) + ":" + std::to_string(problem->location.column) +
         ": " + problem->message;
}

std::string check_error(const std::string& text) {
  try {
    domain::check(dsl::parse_text(text, "corridor.rmdp"));
  } catch (const domain::DomainError& e) {
    return std::to_string(e.location().line) + ":" + std::to_string(e.location().column) + ": " +
           e.message();
  }
  return "no error";
}

}  // namespace

TEST_CASE("an unterminated Prolog comment is reported where it opens", "[prolog_text]") {
  CHECK(problem_of("a.\nb :- c. /* no end\nd.\n") ==
        "4:9: the Prolog comment opened here never ends: expected '*/' (Prolog comments do not "
        "nest)");
  CHECK(problem_of("x /* one */ y") == "");
  CHECK(problem_of("% /* in a line comment\nx") == "");
  CHECK(problem_of("X = '/*', Y = \"/*\"") == "");
  CHECK(problem_of("X = 0'/, Y = 0'*") == "");  // character codes, not a comment
}

TEST_CASE("an unterminated quoted atom or string is reported where it opens", "[prolog_text]") {
  CHECK(problem_of("a :- X = 'it''s', Y = \"q\\\"\", Z = 0''', W = 0'\\\\.\nb :- X = 'open.\n") ==
        "4:10: the Prolog quoted atom opened here never ends: expected a closing '");
  CHECK(problem_of("X = 16'ff'") ==
        "3:14: the Prolog quoted atom opened here never ends: expected a closing '");
  CHECK(problem_of("X = 16'ff, Y = 0'a") == "");
  CHECK(problem_of("s(\"abc") ==
        "3:7: the Prolog string opened here never ends: expected a closing \"");
}

TEST_CASE("brackets nested deeper than the limit are reported at the first one too many",
          "[prolog_text]") {
  std::string deep = "p(" + std::string(10, '[') + std::string(10, ']') + ")";
  CHECK(problem_of(deep, 11) == "");
  CHECK(problem_of(deep, 10) == "3:16: Prolog text nested more than 10 brackets deep");
  CHECK(problem_of("'((((' , \"[[[[\", % ((((\n x", 2) == "");
  // 100,000 nested terms in a goal: refused by the nesting limit before Prolog reads the text.
  std::string goal = "X = ";
  for (int i = 0; i < 100'000; ++i) goal += "f(";
  CHECK_THAT(problem_of(goal),
             Catch::StartsWith("3:2010: Prolog text nested more than 1000 brackets deep"));
}

TEST_CASE("the checker scans every Prolog text of the domain", "[prolog_text][checker]") {
  CHECK(check_error(corridor_with("D =< 1.", "D =< 1. /* unterminated")) ==
        "10:61: the Prolog comment opened here never ends: expected '*/' (Prolog comments do not "
        "nest)");
  CHECK(
      check_error(corridor_with("pre {| at(C), next(C, N) |}", "pre {| at(C), next(C, N) /* |}")) ==
      "14:28: the Prolog comment opened here never ends: expected '*/' (Prolog comments do not "
      "nest)");
  const std::string deep = std::string(2000, '(') + "true" + std::string(2000, ')');
  CHECK(check_error(corridor_with("goal {| at(C), param(goal, C) |}", "goal {| " + deep + " |}")) ==
        "23:1009: Prolog text nested more than 1000 brackets deep");
  CHECK(check_error(corridor_with("constraint one_place {| at(X), at(Y), X \\== Y |}",
                                  "constraint one_place {| at(X), 'at(Y), X \\== Y |}")) ==
        "12:32: the Prolog quoted atom opened here never ends: expected a closing '");
}
