#pragma once
// Parser of the rmdp DSL (`*.rmdp` files) into the syntax tree of rmdp/2_front_end/dsl/ast.hpp.
//
// Only syntax is checked here (and range bounds, include files); names, types and arities are the
// checker's business. Every error is a SyntaxError whose what() reads, without a final newline:
//
//   FILE:LINE:COLUMN: error: MESSAGE
//     <the source line>
//     <spaces>^
//
// where MESSAGE is "expected WHAT" for a syntax error (e.g. "expected ';'", "expected a type name",
// "expected '{|'"), and the caret is under the first offending byte (after blanks and comments;
// at the end of the input: just after the last token). Other messages: "invalid range 'c5..d9':
// <reason>", "cannot open included file "x.pl" (resolved to /abs/x.pl)", "include cycle: a.rmdp
// -> b.rmdp -> a.rmdp", "number out of range: 1e999", "integer out of range: ...", and the
// limits of ParseLimits (see there). An unterminated `{|`, `/*` or string is reported at its
// opening delimiter.
//
// Grammar decisions (beyond the EBNF of the DSL, v1):
//  - keywords are contextual: `add`, `on`, `outcome`, ... are also valid names elsewhere, and a
//    keyword only matches a whole word (`types` is not `type`);
//  - `action` starts an action definition when the name is followed by `{` or by `( X :`,
//    otherwise a declaration of action predicates (`action move(block, block);`);
//  - numbers: [+-]digits[.digits][(e|E)[+-]digits] (no `.5` nor `1.`); horizon: [+-]digits (the
//    sign is kept for the checker to reject); constants: a lower-case name or digits;
//  - strings: no raw end of line inside, only the escapes \" and \\;
//  - `{| ... |}` ends at the first `|}`, whatever it is in (Prolog quotes, comments);
//  - a range is one ast::ConstantItem (not expanded), checked when parsed (see ast::expand);
//  - a file may be included several times when that makes no cycle (its items then repeat);
//  - the only recursive rules are the effect blocks of an outcome (`when`, `forall`,
//    `probabilistic` hold blocks of statements); a block nested deeper than max_effect_nesting is
//    an error at its '{' ("effects nested deeper than 32"), so no input can nest the parser
//    deeply (atoms are flat, Prolog blocks are raw text; the nesting of the Prolog text is the
//    domain checker's business);
//  - `add` and `del` lines directly in an outcome go to ast::Outcome::add / del; its other
//    statements, and every statement of a nested block, to the ast::Effect trees.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::dsl {

/// A syntax error, an invalid range, or an include problem (missing file, cycle) at a location.
class SyntaxError : public Error {
 public:
  /// `source_line` is the text of line location.line (without its end of line).
  SyntaxError(ast::SourceLocation location, std::string message, std::string_view source_line);

  const ast::SourceLocation& location() const noexcept { return location_; }
  /// The bare message (e.g. "expected ';'"), without location and source excerpt.
  const std::string& message() const noexcept { return message_; }

 private:
  ast::SourceLocation location_;
  std::string message_;
};

/// The largest number of constants one range `first..last` may hold. Checked when the range is
/// parsed: "invalid range 'c1..c2000000': it holds 2000000 constants, more than the limit of
/// 1000000".
inline constexpr std::uint64_t max_range_constants = 1'000'000;

/// The deepest nesting of effect blocks (`when`, `forall`, a branch of `probabilistic`) inside an
/// outcome: a block at depth max_effect_nesting + 1 is a SyntaxError at its '{'.
inline constexpr std::size_t max_effect_nesting = 32;

/// Bounds on what parse_file reads, so that no file (a device, a FIFO, an include bomb) can make
/// it hang or exhaust memory. Only regular files are read (opened without blocking). Each bound
/// is reported at the offending include with its value.
struct ParseLimits {
  /// Bytes of all files read for one parse_file call together (the top file and every include).
  std::uint64_t max_total_bytes = std::uint64_t{64} << 20;
  /// Nested includes below the top file (a.rmdp includes b.rmdp: depth 1).
  std::size_t max_include_depth = 64;
  /// Files read through `include`, `facts include` and `kb include`, counting each time a file is
  /// included (a file included by two files counts twice).
  std::size_t max_includes = 1'000;
};

/// Parses DSL source text; `file_name` is used in locations and messages. Does not touch the file
/// system: `include` items stay ast::Include, `facts include` / `kb include` stay unresolved.
ast::File parse_text(std::string_view text, const std::string& file_name);

/// Parses a file (its name in locations is `path` as given) and resolves includes recursively:
/// `include "x.rmdp";` is replaced by the items of x.rmdp (path relative to the including file;
/// their locations name x.rmdp; a cycle is an error), `facts include "f";` parses f's ground atoms
/// (`atom;` lines, comments allowed), `kb include "f.pl";` loads f's text. Throws SyntaxError,
/// or rmdp::Error when `path` itself cannot be read (missing, not a regular file, larger than
/// limits.max_total_bytes).
ast::File parse_file(const std::filesystem::path& path, const ParseLimits& limits = {});

}  // namespace rmdp::dsl
