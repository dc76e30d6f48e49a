// rmdp::kb — an embedded, sandboxed SWI-Prolog engine for knowledge bases.
//
// This header deliberately includes no SWI-Prolog header: every Prolog
// handle is hidden behind opaque integers or the pimpl in engine.cpp.
//
// Threading: the engine is bound to the thread that created it (Prolog's
// "main" engine).  Every member function checks this and throws
// std::logic_error when called from another thread (calling the Prolog C
// API from a thread without a Prolog engine would crash).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rmdp/0_base/base/error.hpp"

namespace rmdp::kb {

// ---------------------------------------------------------------- errors

enum class ErrorKind {
  syntax,       // the text could not be read
  sandbox,      // a clause, directive or query calls something not allowed
  load,         // a clause could not be added (e.g. redefines a builtin)
  runtime,      // a Prolog exception while running a goal
  time_limit,   // the goal ran longer than the time limit
  stack_limit,  // the goal needed more than the stack limit
  usage,        // API misuse (unknown module, bad predicate indicator, ...)
};

[[nodiscard]] std::string_view to_string(ErrorKind kind) noexcept;

struct SourceLocation {
  std::string file;  // source name given to consult(); empty if unknown
  int line = 0;      // 1-based line in `file` (already offset); 0 = unknown
  int column = 0;    // 1-based column; 0 = unknown
};

struct Diagnostic {
  enum class Severity { error, warning };
  Severity severity = Severity::error;
  ErrorKind kind = ErrorKind::runtime;
  SourceLocation where;
  std::string message;

  // "FILE:LINE:COL: error: message" (parts that are unknown are omitted).
  [[nodiscard]] std::string to_string() const;
};

// Base class of everything the engine throws for Prolog-side problems.
// what() is the list of diagnostics, one per line, as Diagnostic::to_string.
class Error : public rmdp::Error {
 public:
  Error(ErrorKind kind, std::vector<Diagnostic> diagnostics);
  [[nodiscard]] ErrorKind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const noexcept { return diags_; }
  // Location of the first diagnostic (may be empty).
  [[nodiscard]] const SourceLocation& where() const noexcept;

 private:
  ErrorKind kind_;
  std::vector<Diagnostic> diags_;
};

// consult() failed; nothing of that consult call was kept.
class ConsultError : public Error {
 public:
  using Error::Error;
};

// A query could not be parsed/checked or raised an exception.
class QueryError : public Error {
 public:
  using Error::Error;
};

// A query exceeded its time or stack limit (kind() tells which).  The
// engine has recovered and can be used for the next query.
class LimitExceeded : public QueryError {
 public:
  using QueryError::QueryError;
};

// ---------------------------------------------------------------- values

// A Prolog term converted to a plain C++ value (deep copy).
class Value {
 public:
  enum class Kind : std::uint8_t { variable, integer, floating, atom, string, list, compound };

  Value() = default;  // an unbound variable
  static Value integer(std::int64_t v);
  static Value floating(double v);
  static Value atom(std::string name);
  static Value string(std::string text);
  static Value list(std::vector<Value> elements);
  static Value compound(std::string functor, std::vector<Value> args);

  [[nodiscard]] Kind kind() const noexcept { return kind_; }
  [[nodiscard]] bool is_variable() const noexcept { return kind_ == Kind::variable; }
  [[nodiscard]] std::int64_t as_integer() const;  // throws std::logic_error on kind mismatch
  [[nodiscard]] double as_floating() const;
  // Atom name, string text or compound functor name.
  [[nodiscard]] const std::string& name() const;
  // List elements or compound arguments.
  [[nodiscard]] std::span<const Value> args() const noexcept { return args_; }
  [[nodiscard]] std::size_t arity() const noexcept { return args_.size(); }

  // Prolog-like rendering: foo(bar, [1, 2], "s"), quoted atoms where needed.
  [[nodiscard]] std::string to_string() const;

  friend bool operator==(const Value&, const Value&) = default;

 private:
  Kind kind_ = Kind::variable;
  std::int64_t int_ = 0;
  double float_ = 0.0;
  std::string text_;
  std::vector<Value> args_;
};

// Solutions of a query: one row per solution, one Value per named
// variable (variables whose name starts with '_' are not reported).
struct Solutions {
  std::vector<std::string> variables;
  std::vector<std::vector<Value>> rows;

  [[nodiscard]] std::size_t size() const noexcept { return rows.size(); }
  [[nodiscard]] bool empty() const noexcept { return rows.empty(); }
  // Value of `variable` in row `row`; throws std::out_of_range.
  [[nodiscard]] const Value& at(std::size_t row, std::string_view variable) const;
};

// ------------------------------------------------- fast path: symbols/atoms

class Engine;

// An interned Prolog atom.  Cheap to copy/compare/hash; valid for the
// lifetime of the engine (the engine keeps it registered with atom-GC).
class Symbol {
 public:
  constexpr Symbol() = default;
  [[nodiscard]] constexpr std::uintptr_t handle() const noexcept { return h_; }
  friend constexpr bool operator==(Symbol, Symbol) = default;
  friend constexpr auto operator<=>(Symbol, Symbol) = default;

 private:
  friend class Engine;
  friend class Constant;
  constexpr explicit Symbol(std::uintptr_t h) : h_(h) {}
  std::uintptr_t h_ = 0;
};

// Argument of a ground atom: a symbol or a (64-bit) integer.
class Constant {
 public:
  constexpr Constant() = default;
  constexpr Constant(Symbol s)
      : kind_(Kind::symbol), bits_(s.handle()) {}  // NOLINT: implicit by design
  static constexpr Constant integer(std::int64_t v) {
    Constant c;
    c.kind_ = Kind::integer;
    c.bits_ = static_cast<std::uint64_t>(v);
    return c;
  }
  [[nodiscard]] constexpr bool is_symbol() const noexcept { return kind_ == Kind::symbol; }
  [[nodiscard]] constexpr bool is_integer() const noexcept { return kind_ == Kind::integer; }
  [[nodiscard]] constexpr Symbol symbol() const noexcept {
    return is_symbol() ? Symbol(static_cast<std::uintptr_t>(bits_)) : Symbol();
  }
  [[nodiscard]] constexpr std::int64_t as_integer() const noexcept {
    return static_cast<std::int64_t>(bits_);
  }
  friend constexpr bool operator==(const Constant& a, const Constant& b) noexcept {
    return a.kind_ == b.kind_ && a.bits_ == b.bits_;
  }

 private:
  enum class Kind : std::uint8_t { symbol, integer };
  Kind kind_ = Kind::integer;
  std::uint64_t bits_ = 0;
};

// A ground, flat atom such as at(c17) or adjacent(c1, c2) or pos(3, 4).
struct GroundAtom {
  Symbol predicate;
  std::vector<Constant> args;
  friend bool operator==(const GroundAtom&, const GroundAtom&) = default;
};

// ---------------------------------------------------------------- engine

// Bounds of the limits below; a limit outside them is refused with
// std::invalid_argument naming the setting.
inline constexpr std::chrono::milliseconds kMaxTimeLimit{std::chrono::hours(24)};
inline constexpr std::size_t kMinStackLimit = std::size_t{1} << 20;

struct EngineOptions {
  // Default wall-clock limit for every query and goal directive: more than 0
  // and at most kMaxTimeLimit.  (A QueryOptions::time_limit of 0 turns the
  // limit off for one query.)
  std::chrono::milliseconds time_limit{5000};
  // Default Prolog stack limit (all stacks together), bytes: at least
  // kMinStackLimit and at most the physical memory of the machine.
  std::size_t stack_limit_bytes = std::size_t{512} << 20;
  // The time limit is cooperative: Prolog handles the watchdog's signal
  // between calls, so one long built-in call (X is 7^1000000000, a 10^9-
  // character atom) runs to its end, and code that intercepts every
  // exception can keep going.  When a query is still running
  // `unresponsive_after` past its limit, the watchdog thread calls this
  // handler once for that query, with an error that names the query and its
  // file (and line, for a directive).  The handler runs on the watchdog
  // thread while the query goes on: it must not call the engine, and should
  // not block.  Empty (the default): nothing happens, because a library must
  // never end its host program; a process that compiles untrusted domains
  // on its own (such as a confined child) can report and _exit here.
  std::function<void(const Diagnostic&)> on_unresponsive;
  // Grace period before on_unresponsive is called: more than 0, at most kMaxTimeLimit.
  std::chrono::milliseconds unresponsive_after{1000};
  // argv[0] for PL_initialise (used to find the Prolog home).  Empty: the
  // swipl executable recorded at build time, else "rmdp".
  std::string program;
  // FOR TESTS ONLY: false skips the sandbox check of clauses, directives and
  // queries, to show that the operating-system confinement of a confined
  // compile holds on its own.  Never false for untrusted code.
  bool check_sandbox = true;
};

// Per-query overrides of the EngineOptions limits (checked against the same bounds).
struct QueryOptions {
  std::optional<std::chrono::milliseconds> time_limit;  // 0 ms = no limit for this query
  std::optional<std::size_t> stack_limit_bytes;
  std::size_t max_solutions = std::numeric_limits<std::size_t>::max();
};

// Throw std::invalid_argument, naming the setting, if a limit is out of its
// bounds.  The engine checks EngineOptions when it starts and QueryOptions
// on every call; callers can check settings up front.
void validate(const EngineOptions& options);
void validate(const QueryOptions& options);

// One chunk of Prolog text with its origin.  For a block that starts at
// line L of a .rmdp file, pass first_line = L: reported lines are lines of
// that file.
struct Source {
  std::string_view text;
  std::string_view name;
  int first_line = 1;
};

class PreparedQuery;
class StateQuery;

class Engine {
 public:
  // The process-wide engine; initialised with default options on first use.
  static Engine& instance();
  // Initialise explicitly (must be the first use; throws std::logic_error
  // if the engine already exists).
  static Engine& initialise(const EngineOptions& options);
  // True once SWI-Prolog has been initialised in this process (by us or by
  // the host program); a process must not fork work that starts its own then.
  [[nodiscard]] static bool prolog_initialised() noexcept;

  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  ~Engine();

  [[nodiscard]] const EngineOptions& options() const noexcept;

  // Read, sandbox-check and add the clauses of `sources` to `module`
  // (created on first use, e.g. "kb_<domain>").  All-or-nothing: on any
  // error nothing is added and ConsultError lists every problem found.
  // Returns warnings (e.g. singleton variables).  Goal directives run after
  // all clauses are added, under the limits of `opts`.
  std::vector<Diagnostic> consult(std::string_view module, std::span<const Source> sources,
                                  const QueryOptions& opts = {});
  std::vector<Diagnostic> consult(std::string_view module, std::string_view text,
                                  std::string_view source_name, int first_line = 1,
                                  const QueryOptions& opts = {});

  // Declare predicates ("at/1") dynamic, e.g. fluents, before consulting
  // rules that use them.
  void declare_dynamic(std::string_view module, const std::vector<std::string>& indicators);

  // Remove all predicates of a knowledge-base module.
  void unload(std::string_view module);

  // Parse, check and run a goal given as text; all solutions.
  Solutions query_all(std::string_view module, std::string_view goal,
                      const QueryOptions& opts = {});
  // True if the goal has at least one solution.
  bool succeeds(std::string_view module, std::string_view goal, const QueryOptions& opts = {});

  // Parse and check once, run many times.  `parameters` name variables of
  // the goal that are bound by the caller on each run.
  PreparedQuery prepare(std::string_view module, std::string_view goal,
                        std::vector<std::string> parameters = {});

  // Fast assert/derive/retract cycles over a state's fluents.
  StateQuery state_query(std::string_view module, const std::vector<std::string>& fluents,
                         const std::vector<std::string>& derived);

  // Intern a symbol (Prolog atom, UTF-8).
  Symbol symbol(std::string_view name);
  // Name of a symbol (UTF-8).  The reference stays valid while the engine lives.
  const std::string& name(Symbol s);
  // Render a ground atom as text, e.g. "at(c17)".
  std::string to_string(const GroundAtom& atom);

  struct Impl;  // engine.cpp

 private:
  explicit Engine(const EngineOptions& options);
  static Symbol make_symbol(std::uintptr_t handle);
  friend class PreparedQuery;
  friend class StateQuery;
  std::unique_ptr<Impl> impl_;
};

class PreparedQuery {
 public:
  PreparedQuery(PreparedQuery&&) noexcept;
  PreparedQuery& operator=(PreparedQuery&&) noexcept;
  PreparedQuery(const PreparedQuery&) = delete;
  PreparedQuery& operator=(const PreparedQuery&) = delete;
  ~PreparedQuery();

  // `arguments` bind the parameters given to Engine::prepare, in order.
  Solutions all(std::span<const Value> arguments = {}, const QueryOptions& opts = {});
  bool succeeds(std::span<const Value> arguments = {}, const QueryOptions& opts = {});
  [[nodiscard]] const std::vector<std::string>& variables() const noexcept { return variables_; }

 private:
  friend class Engine;
  PreparedQuery(Engine& engine, std::uintptr_t module, void* record,
                std::vector<std::string> variables, std::size_t n_parameters, std::string text);
  Engine* engine_ = nullptr;
  std::uintptr_t module_ = 0;  // atom_t, registered
  void* record_ = nullptr;     // record_t of q(Goal, OutVars, ParamVars, Names)
  std::vector<std::string> variables_;
  std::size_t n_parameters_ = 0;
  std::string text_;
  std::size_t context_ = 0;  // its description for the watchdog (engine.cpp)
};

class StateQuery {
 public:
  StateQuery(StateQuery&&) noexcept;
  StateQuery& operator=(StateQuery&&) noexcept;
  StateQuery(const StateQuery&) = delete;
  StateQuery& operator=(const StateQuery&) = delete;
  ~StateQuery();

  // Assert `state` (atoms of the declared fluents), collect every solution
  // of the derived predicates (sorted, duplicates removed), retract all
  // fluent clauses.  Results must be flat ground atoms.
  std::vector<GroundAtom> evaluate(std::span<const GroundAtom> state,
                                   const QueryOptions& opts = {});
  void evaluate(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                const QueryOptions& opts = {});
  // As above, but results that are not flat ground atoms (terms carrying numbers or lists, e.g.
  // computed outcomes) are returned as Values in `terms` instead of raising an error.
  void evaluate(std::span<const GroundAtom> state, std::vector<GroundAtom>& atoms,
                std::vector<Value>& terms, const QueryOptions& opts = {});

 private:
  friend class Engine;
  struct Fluent {
    std::uintptr_t name;  // atom_t
    std::size_t arity;
    std::uintptr_t functor;  // functor_t
  };
  StateQuery(Engine& engine, std::uintptr_t module, void* record, std::vector<Fluent> fluents);
  void evaluate_into(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                     std::vector<Value>* terms, const QueryOptions& opts);
  Engine* engine_ = nullptr;
  std::uintptr_t module_ = 0;  // atom_t, registered
  void* record_ = nullptr;     // record_t of s(FluentHeads, DerivedGoals)
  std::vector<Fluent> fluents_;
  std::size_t context_ = 0;  // its description for the watchdog (engine.cpp)
};

}  // namespace rmdp::kb

template <>
struct std::hash<rmdp::kb::Symbol> {
  std::size_t operator()(rmdp::kb::Symbol s) const noexcept {
    return std::hash<std::uintptr_t>{}(s.handle());
  }
};
