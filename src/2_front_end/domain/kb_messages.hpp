#pragma once
// The compiler wraps the user's goals in clauses of generated predicates (`'$rmdp_act_0'(...) :-
// <pre>`) inside a knowledge-base module of its own. The engine's messages name those; this
// class turns them back into the user's constructs ("the precondition of action 'move'") and
// their places, and moves columns of a generated clause's first line back onto the user's text.

#include <cstddef>
#include <string>
#include <vector>

#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::domain {

class KbMessages {
 public:
  KbMessages() = default;
  /// `module` is the knowledge-base module's name: it is never shown.
  explicit KbMessages(std::string module) : module_(std::move(module)) {}

  /// A generated predicate (its name without quotes) and what it stands for, e.g.
  /// ("$rmdp_violated_1", "constraint 'one_place'", the constraint's place).
  void name(std::string predicate, std::string construct, SourceLocation location);

  /// A source whose user text starts `prefix` bytes into its first line (the generated head),
  /// at `start` in the user's file (a kb block's text starts after `{|`: prefix 0).
  void text(std::size_t prefix, SourceLocation start);

  /// The message with every generated name and the module replaced (see the header comment).
  std::string translate(const std::string& message) const;

  /// Rethrows `error` (of the same class) with translated messages and corrected columns;
  /// `context`, when given, replaces the engine's "`state query`" (e.g. "state at(3)").
  [[noreturn]] void rethrow(const kb::Error& error, const std::string& context = {}) const;

 private:
  struct Name {
    std::string predicate, construct;
    SourceLocation location;
  };
  struct Text {
    std::size_t prefix;
    SourceLocation start;
  };
  kb::Diagnostic translate(kb::Diagnostic diagnostic, const std::string& context) const;

  std::string module_;
  std::vector<Name> names_;
  std::vector<Text> texts_;
};

}  // namespace rmdp::domain
