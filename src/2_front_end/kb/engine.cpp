// rmdp::kb — embedded SWI-Prolog engine.  See engine.hpp and NOTES.md.
#include "rmdp/2_front_end/kb/engine.hpp"

#include <SWI-Prolog.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#ifndef RMDP_SWIPL_EXECUTABLE
#define RMDP_SWIPL_EXECUTABLE ""
#endif

namespace rmdp::kb {
namespace detail {
namespace {

// The Prolog half of the engine (kb_runtime.pl), embedded at build time.
constexpr const char kRuntimeSource[] =
#include "kb_runtime_pl.inc"
    ;

// ------------------------------------------------------------ RAII guards

// A foreign frame: every term_t created while it is open is released, and
// every binding made is undone, when it is discarded.  Without a frame,
// term refs created by C code called from outside Prolog live forever.
//
// The frame also marks the string-buffer stack and releases it on exit.
// Text conversions such as PL_atom_mbchars and PL_get_nchars with REP_UTF8
// push a conversion buffer there even with BUF_DISCARDABLE; inside a
// foreign predicate Prolog pops them when the predicate returns, but C code
// calling into Prolog from outside must do it itself.  Without the mark,
// every converted compound term left a buffer behind until libswipl
// aborted with "Too many stacked strings".
class ForeignFrame {
 public:
  ForeignFrame() : fid_(PL_open_foreign_frame()) {
    if (fid_ == 0)
      throw std::runtime_error("rmdp::kb: PL_open_foreign_frame failed (out of local stack)");
    PL_mark_string_buffers(&strings_);
  }
  ~ForeignFrame() {
    PL_release_string_buffers_from_mark(strings_);
    PL_discard_foreign_frame(fid_);
  }
  ForeignFrame(const ForeignFrame&) = delete;
  ForeignFrame& operator=(const ForeignFrame&) = delete;
  // Undo bindings and release term refs made since the frame was opened.
  void rewind() { PL_rewind_foreign_frame(fid_); }

 private:
  fid_t fid_;
  buf_mark_t strings_ = 0;
};

// An open query.  PL_cut_query keeps the bindings (needed to read results);
// the enclosing ForeignFrame then discards them.  Must be destroyed before
// the frame it was opened in.
//
// PL_Q_NORMAL, not PL_Q_NODEBUG: with PL_Q_NODEBUG the VM does not call
// user:prolog_exception_hook/4, which we need to locate runtime errors in
// the knowledge base (observed with 9.0.4).  The debugger cannot start
// anyway: PL_Q_CATCH_EXCEPTION, debug_on_error=false, and the runtime
// catches every exception itself.
class OpenQuery {
 public:
  OpenQuery(predicate_t pred, term_t args)
      : qid_(PL_open_query(nullptr, PL_Q_NORMAL | PL_Q_CATCH_EXCEPTION, pred, args)) {
    if (qid_ == 0) throw std::runtime_error("rmdp::kb: PL_open_query failed (out of stack)");
  }
  ~OpenQuery() { close(); }
  OpenQuery(const OpenQuery&) = delete;
  OpenQuery& operator=(const OpenQuery&) = delete;

  bool next() { return PL_next_solution(qid_) != 0; }
  [[nodiscard]] term_t exception() const { return PL_exception(qid_); }
  void close() {
    if (qid_ != 0) {
      PL_cut_query(qid_);
      qid_ = 0;
    }
  }

 private:
  qid_t qid_;
};

// Releases the string buffers pushed by one text conversion (see
// ForeignFrame): a single query may convert any number of terms.
class StringsMark {
 public:
  StringsMark() { PL_mark_string_buffers(&mark_); }
  ~StringsMark() { PL_release_string_buffers_from_mark(mark_); }
  StringsMark(const StringsMark&) = delete;
  StringsMark& operator=(const StringsMark&) = delete;

 private:
  buf_mark_t mark_ = 0;
};

// A record (a copy of a term outside the stacks), e.g. a prepared goal.
struct RecordDeleter {
  void operator()(record_t r) const noexcept {
    if (r != nullptr) PL_erase(r);
  }
};

// ------------------------------------------------------------ term helpers

// One error diagnostic without location, as a vector (built without an
// initializer_list: GCC 12 warns -Wmaybe-uninitialized on those).
std::vector<Diagnostic> one_diag(ErrorKind kind, std::string message, SourceLocation where = {}) {
  std::vector<Diagnostic> v(1);
  v[0].kind = kind;
  v[0].message = std::move(message);
  v[0].where = std::move(where);
  return v;
}

[[noreturn]] void throw_internal(const std::string& what) {
  throw Error(ErrorKind::runtime,
              one_diag(ErrorKind::runtime, "internal error in rmdp::kb engine: " + what));
}

void check(int rc, const char* what) {
  if (rc == 0) throw_internal(what);
}

std::string text_of(term_t t) {
  StringsMark mark;
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s,
                     CVT_ATOM | CVT_STRING | CVT_INTEGER | CVT_FLOAT | REP_UTF8 | BUF_DISCARDABLE))
    return {};
  return std::string(s, len);
}

std::string writeq_of(term_t t) {
  StringsMark mark;
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s, CVT_WRITEQ | REP_UTF8 | BUF_DISCARDABLE))
    return "<unprintable term>";
  return std::string(s, len);
}

int int_of(term_t t) {
  int v = 0;
  return PL_get_integer(t, &v) ? v : 0;
}

term_t arg(term_t t, size_t i) {
  term_t a = PL_new_term_ref();
  check(PL_get_arg(i, t, a), "PL_get_arg");
  return a;
}

void put_text(term_t t, std::string_view s, int type = PL_STRING) {
  check(PL_put_chars(t, type | REP_UTF8, s.size(), s.data()), "PL_put_chars");
}

// Iterate over a proper list.
template <class F>
void for_each_element(term_t list, F&& f) {
  term_t tail = PL_copy_term_ref(list);
  term_t head = PL_new_term_ref();
  while (PL_get_list(tail, head, tail)) f(head);
}

ErrorKind kind_from_text(const std::string& k) {
  if (k == "syntax") return ErrorKind::syntax;
  if (k == "sandbox") return ErrorKind::sandbox;
  if (k == "load") return ErrorKind::load;
  if (k == "time_limit") return ErrorKind::time_limit;
  if (k == "stack_limit") return ErrorKind::stack_limit;
  if (k == "usage") return ErrorKind::usage;
  return ErrorKind::runtime;  // runtime, singleton, ...
}

// diag(Severity, Kind, File, Line, Col, Msg)
Diagnostic diag_of(term_t d) {
  Diagnostic out;
  out.severity =
      text_of(arg(d, 1)) == "warning" ? Diagnostic::Severity::warning : Diagnostic::Severity::error;
  out.kind = kind_from_text(text_of(arg(d, 2)));
  out.where.file = text_of(arg(d, 3));
  out.where.line = int_of(arg(d, 4));
  out.where.column = int_of(arg(d, 5));
  out.message = text_of(arg(d, 6));
  return out;
}

// error(Kind, Msg, File, Line, Col)  ->  QueryError / LimitExceeded
[[noreturn]] void throw_query_error(term_t e) {
  const ErrorKind k = kind_from_text(text_of(arg(e, 1)));
  SourceLocation where;
  where.file = text_of(arg(e, 3));
  where.line = int_of(arg(e, 4));
  where.column = int_of(arg(e, 5));
  auto diags = one_diag(k, text_of(arg(e, 2)), std::move(where));
  if (k == ErrorKind::time_limit || k == ErrorKind::stack_limit)
    throw LimitExceeded(k, std::move(diags));
  throw QueryError(k, std::move(diags));
}

// Guards the C++ stack against s(s(s(...))) and cyclic terms: 2,000 levels fit in every stack the
// engine runs on, also with the larger frames of a sanitizer build (10,000 overflowed 8 MB there).
constexpr int kMaxValueDepth = 2000;

// ------------------------------------------------------------ nesting limit

// The engine runs libswipl with --no-signals, which also turns off its
// C-stack guard (a SIGSEGV handler on an alternate signal stack): reading
// text nested about 15,000 brackets deep, or compiling a clause with a
// 75,000-deep operator chain such as 1+1+...+1, overflows the C stack of
// the calling thread and kills the process.  Both recursions are bounded
// by refusing deeper terms first: the brackets of the text are counted
// before Prolog reads it (bracket_excess), and the depth of every term
// read is measured without recursion (too_deep) before anything else
// touches it.  1,000 levels need well under 1 MB of C stack.
constexpr int kMaxNesting = 1000;

struct TextPosition {
  int line = 0;    // 1-based, in the text
  int column = 0;  // 1-based
};

// Position of the first bracket in `text` that opens level kMaxNesting + 1,
// skipping comments, quoted items and 0'c character codes.  The count is
// reset at each clause end (". "), so one unbalanced clause cannot make
// the rest of the text look deep.
std::optional<TextPosition> bracket_excess(std::string_view text) {
  int depth = 0, line = 1;
  std::size_t line_start = 0;
  const std::size_t n = text.size();
  const auto alnum = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  };
  const auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  };
  const auto newline = [&](std::size_t i) {
    ++line;
    line_start = i + 1;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      newline(i);
    } else if (c == '%') {
      while (i + 1 < n && text[i + 1] != '\n') ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      for (i += 2; i + 1 < n && !(text[i] == '*' && text[i + 1] == '/'); ++i)
        if (text[i] == '\n') newline(i);
      ++i;
    } else if (c == '0' && i + 1 < n && text[i + 1] == '\'' && (i == 0 || !alnum(text[i - 1]))) {
      i += 2;  // now at the character of 0'c
      if (i < n && text[i] == '\\')
        ++i;  // an escape such as 0'\n: skip the escaped character too
      else if (i + 1 < n && text[i] == '\'' && text[i + 1] == '\'')
        ++i;  // the quote written twice
      if (i < n && text[i] == '\n') newline(i);
    } else if (c == '\'' || c == '"' || c == '`') {
      for (++i; i < n; ++i) {
        if (text[i] == '\\') {
          ++i;
          if (i < n && text[i] == '\n') newline(i);
        } else if (text[i] == c) {
          if (i + 1 < n && text[i + 1] == c)
            ++i;  // doubled quote
          else
            break;
        } else if (text[i] == '\n') {
          newline(i);
        }
      }
    } else if (c == '(' || c == '[' || c == '{') {
      if (++depth > kMaxNesting) return TextPosition{line, static_cast<int>(i - line_start) + 1};
    } else if (c == ')' || c == ']' || c == '}') {
      if (depth > 0) --depth;
    } else if (c == '.' && (i + 1 == n || space(text[i + 1]) || text[i + 1] == '%') &&
               (i == 0 || std::strchr("#$&*+-./:<=>?@^~\\", text[i - 1]) == nullptr)) {
      depth = 0;  // end of a clause
    }
  }
  return std::nullopt;
}

std::string nesting_message(const char* what) {
  static_assert(kMaxNesting == 1000, "update the message");
  return std::string(what) +
         " is nested more than 1,000 levels deep (the limit for knowledge-base text)";
}

void check_query_nesting(std::string_view goal) {
  if (const auto at = bracket_excess(goal))
    throw QueryError(ErrorKind::syntax, one_diag(ErrorKind::syntax, nesting_message("query"),
                                                 SourceLocation{"<query>", at->line, at->column}));
}

// A list cell or a control construct that chains goals to the right (A, B / A ; B / A -> B /
// A *-> B).  Their second argument continues the chain: the reader and the clause compiler walk
// such chains without recursing in C, so a body of 100,000 goals is as deep as one of two.
bool is_chain_cell(term_t t) {
  static const functor_t chains[] = {
      PL_new_functor(PL_new_atom(","), 2), PL_new_functor(PL_new_atom(";"), 2),
      PL_new_functor(PL_new_atom("->"), 2), PL_new_functor(PL_new_atom("*->"), 2)};
  if (PL_is_pair(t)) return true;
  for (const functor_t f : chains)
    if (PL_is_functor(t, f)) return true;
  return false;
}

// True if term `t` is nested more than `max` levels deep.  List tails and
// the right-hand sides of goal chains do not count (a list of a million
// elements is one level), every other argument does.  Uses an explicit stack with one term
// reference per level, never the C stack.  Precondition: `t` is acyclic (read terms are).
bool too_deep(term_t t, int max) {
  struct Level {
    term_t term;
    std::size_t next;  // next argument to visit, 1-based
    std::size_t arity;
  };
  std::vector<Level> stack;
  std::vector<term_t> refs;  // refs[d]: the term visited at level d
  // Push `src` if it is compound; false if that exceeds `max`.
  const auto enter = [&](term_t src) {
    atom_t name = 0;
    std::size_t arity = 0;
    if (!PL_get_compound_name_arity(src, &name, &arity)) return true;
    if (static_cast<int>(stack.size()) >= max) return false;
    if (refs.size() == stack.size()) refs.push_back(PL_new_term_ref());
    const term_t r = refs[stack.size()];
    if (!PL_put_term(r, src)) return false;
    stack.push_back(Level{r, 1, arity});
    return true;
  };
  if (!enter(t)) return true;
  while (!stack.empty()) {
    Level& top = stack.back();
    if (top.next > top.arity) {
      stack.pop_back();
      continue;
    }
    const std::size_t i = top.next++;
    if (i == 2 && top.arity == 2 && is_chain_cell(top.term)) {  // a chain's tail: same level
      if (!PL_get_arg(2, top.term, top.term)) return false;
      atom_t name = 0;
      std::size_t arity = 0;
      if (PL_get_compound_name_arity(top.term, &name, &arity)) {
        top.next = 1;
        top.arity = arity;
      } else {
        stack.pop_back();
      }
      continue;
    }
    const std::size_t level = stack.size();
    if (refs.size() == level) refs.push_back(PL_new_term_ref());
    if (!PL_get_arg(i, top.term, refs[level])) return false;
    if (!enter(refs[level])) return true;
  }
  return false;
}

// An atom, or a compound whose arguments are all atoms or integers.
bool is_flat_ground(term_t t) {
  atom_t name = 0;
  size_t arity = 0;
  if (!PL_get_name_arity(t, &name, &arity)) return false;
  term_t x = PL_new_term_ref();
  for (size_t i = 1; i <= arity; ++i) {
    if (!PL_get_arg(i, t, x)) return false;
    if (!PL_is_atom(x) && !PL_is_integer(x)) return false;
  }
  return true;
}

Value value_of(term_t t, int depth) {
  if (depth > kMaxValueDepth)
    throw QueryError(
        ErrorKind::runtime,
        one_diag(ErrorKind::runtime, "a result term is nested more than " +
                                         std::to_string(kMaxValueDepth) + " levels deep"));
  switch (PL_term_type(t)) {
    case PL_VARIABLE:
      return Value{};
    case PL_INTEGER: {
      int64_t v = 0;
      if (!PL_get_int64(t, &v))
        throw QueryError(
            ErrorKind::runtime,
            one_diag(ErrorKind::runtime, "integer does not fit in 64 bits: " + writeq_of(t)));
      return Value::integer(v);
    }
    case PL_FLOAT: {
      double v = 0;
      check(PL_get_float(t, &v), "PL_get_float");
      return Value::floating(v);
    }
    case PL_ATOM:
      return Value::atom(text_of(t));
    case PL_NIL:
      return Value::list({});
    case PL_STRING:
      return Value::string(text_of(t));
    case PL_LIST_PAIR: {
      term_t tail = PL_new_term_ref();
      size_t len = 0;
      if (PL_skip_list(t, tail, &len) == PL_LIST) {
        std::vector<Value> elems;
        elems.reserve(len);
        for_each_element(t, [&](term_t h) { elems.push_back(value_of(h, depth + 1)); });
        return Value::list(std::move(elems));
      }
      [[fallthrough]];  // partial list: '[|]'(H, T)
    }
    case PL_TERM: {
      atom_t name = 0;
      size_t arity = 0;
      check(PL_get_compound_name_arity(t, &name, &arity), "PL_get_compound_name_arity");
      std::string fname;
      {
        StringsMark mark;
        size_t len = 0;
        char* s = nullptr;
        check(PL_atom_mbchars(name, &len, &s, REP_UTF8 | BUF_DISCARDABLE), "PL_atom_mbchars");
        fname.assign(s, len);
      }
      std::vector<Value> args;
      args.reserve(arity);
      term_t a = PL_new_term_ref();
      for (size_t i = 1; i <= arity; ++i) {
        check(PL_get_arg(i, t, a), "PL_get_arg");
        args.push_back(value_of(a, depth + 1));
      }
      return Value::compound(std::move(fname), std::move(args));
    }
    default:  // rationals, blobs, dicts: give their printed form
      return Value::string(writeq_of(t));
  }
}

void put_value(term_t t, const Value& v, int depth = 0) {
  if (depth > kMaxValueDepth) throw std::invalid_argument("rmdp::kb: value nested too deeply");
  switch (v.kind()) {
    case Value::Kind::variable:
      PL_put_variable(t);
      return;
    case Value::Kind::integer:
      check(PL_put_int64(t, v.as_integer()), "PL_put_int64");
      return;
    case Value::Kind::floating:
      check(PL_put_float(t, v.as_floating()), "PL_put_float");
      return;
    case Value::Kind::atom:
      put_text(t, v.name(), PL_ATOM);
      return;
    case Value::Kind::string:
      put_text(t, v.name(), PL_STRING);
      return;
    case Value::Kind::list: {
      term_t h = PL_new_term_ref();
      PL_put_nil(t);
      auto elems = v.args();
      for (auto it = elems.rbegin(); it != elems.rend(); ++it) {
        put_value(h, *it, depth + 1);
        check(PL_cons_list(t, h, t), "PL_cons_list");
      }
      return;
    }
    case Value::Kind::compound: {
      auto args = v.args();
      if (args.empty()) {  // zero-argument compound: pass as the atom
        put_text(t, v.name(), PL_ATOM);
        return;
      }
      term_t av = PL_new_term_refs(static_cast<int>(args.size()));
      for (size_t i = 0; i < args.size(); ++i) put_value(av + i, args[i], depth + 1);
      atom_t a = PL_new_atom_mbchars(REP_UTF8, v.name().size(), v.name().data());
      const int ok = PL_cons_functor_v(t, PL_new_functor(a, args.size()), av);
      PL_unregister_atom(a);
      check(ok, "PL_cons_functor_v");
      return;
    }
  }
}

Solutions rows_of(term_t names, term_t rows) {
  Solutions out;
  for_each_element(names, [&](term_t n) { out.variables.push_back(text_of(n)); });
  for_each_element(rows, [&](term_t row) {
    std::vector<Value> r;
    r.reserve(out.variables.size());
    for_each_element(row, [&](term_t v) { r.push_back(value_of(v, 0)); });
    out.rows.push_back(std::move(r));
  });
  return out;
}

std::atomic<bool> g_engine_alive{false};

// ------------------------------------------------------------ limit checks

std::size_t physical_memory() {
  static const std::size_t bytes = [] {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page)
                                 : std::numeric_limits<std::size_t>::max();
  }();
  return bytes;
}

std::string seconds_text(std::chrono::milliseconds ms) {
  std::ostringstream os;
  os << static_cast<double>(ms.count()) / 1000.0 << " s";
  return os.str();
}

// `zero_allowed`: 0 turns the limit off (per query only).
void check_time_limit(const char* setting, std::chrono::milliseconds t, bool zero_allowed) {
  if ((zero_allowed ? t.count() >= 0 : t.count() > 0) && t <= kMaxTimeLimit) return;
  throw std::invalid_argument(std::string(setting) + " must be " +
                              (zero_allowed ? "0 (no limit) or a positive" : "a positive") +
                              " number of seconds, at most " + seconds_text(kMaxTimeLimit) +
                              " (got " + seconds_text(t) + ")");
}

void check_stack_limit(const char* setting, std::size_t bytes) {
  if (bytes >= kMinStackLimit && bytes <= physical_memory()) return;
  std::ostringstream os;
  os << setting << " must be at least " << (kMinStackLimit >> 20)
     << " MB and at most the physical memory (" << (physical_memory() >> 20) << " MB); got "
     << bytes << " bytes";
  throw std::invalid_argument(os.str());
}

void check_options(const EngineOptions& o) {
  check_time_limit("time_limit", o.time_limit, false);
  check_stack_limit("stack_limit", o.stack_limit_bytes);
  check_time_limit("unresponsive_after", o.unresponsive_after, false);
}

void check_options(const QueryOptions& o) {
  if (o.time_limit) check_time_limit("time_limit", *o.time_limit, true);
  if (o.stack_limit_bytes) check_stack_limit("stack_limit", *o.stack_limit_bytes);
}

// ------------------------------------------------------------ query contexts

// What is running, for the watchdog's report of a query that does not stop.
// Descriptions of prepared and state queries are built once, when they are
// created, and stay at a fixed index; ad-hoc queries and goal directives
// share slot 0, rewritten per call.  The Prolog thread only selects an
// index before a query (no allocation on the per-state path); the watchdog
// thread copies a description under the mutex, and only when it reports.
class QueryContexts {
 public:
  QueryContexts() { slots_.emplace_back(); }
  // A fixed description; returns its index.
  std::size_t add(std::string text, SourceLocation where) {
    std::lock_guard lock(mu_);
    slots_.push_back(Diagnostic{});
    slots_.back().message = std::move(text);
    slots_.back().where = std::move(where);
    return slots_.size() - 1;
  }
  void set_adhoc(std::string_view text, SourceLocation where) {
    std::lock_guard lock(mu_);
    slots_.front().message.assign(text);
    slots_.front().where = std::move(where);
    current = 0;
  }
  [[nodiscard]] Diagnostic copy(std::size_t index) const {
    std::lock_guard lock(mu_);
    return index < slots_.size() ? slots_[index] : Diagnostic{};
  }
  std::size_t current = 0;  // Prolog thread only: the context of the next arm()

 private:
  mutable std::mutex mu_;
  std::deque<Diagnostic> slots_;  // .message: the query text, .where: its location
};

// ------------------------------------------------------------ watchdog

// Enforces query time limits.  arm() only stores a deadline and a
// generation number (a clock read and two atomic stores: no system call,
// no wake-up), so it is cheap enough to run for every state of a sweep.
// The watchdog thread polls every `kTick` while something is armed and,
// once the deadline has passed, raises a Prolog-only signal in the Prolog
// thread (PL_thread_raise is safe from a non-Prolog thread).  The signal
// handler (rmdp_kb_rt:on_timeout/1) asks expired() and throws
// time_limit_exceeded.  Stale signals (query already finished or a newer
// one armed) are ignored because the generation no longer matches.  While
// expired, the signal is re-raised every tick, so KB code that catches
// the exception cannot keep running.
//
// A single long built-in (a 10^9-character atom, 7^1000000000) handles no
// signal until it returns, and code that intercepts every exception can
// outlast the abort.  If a query is still running `grace` after its
// deadline, the watchdog calls the on_unresponsive handler once, from its
// own thread, with the context recorded when the query was armed.
class Watchdog {
 public:
  using clock = std::chrono::steady_clock;
  static constexpr auto kTick = std::chrono::milliseconds(10);
  static constexpr auto kIdleAfter = std::chrono::milliseconds(200);
  static constexpr auto kAbortAfter = std::chrono::milliseconds(250);

  Watchdog(int prolog_thread, int signal, QueryContexts& contexts,
           std::function<void(const Diagnostic&)> on_unresponsive, clock::duration grace)
      : tid_(prolog_thread),
        sig_(signal),
        contexts_(contexts),
        on_unresponsive_(std::move(on_unresponsive)),
        grace_(grace),
        thread_([this] { run(); }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  void arm(double seconds) {
    const auto now = clock::now().time_since_epoch();
    const auto d =
        now + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(seconds));
    deadline_.store(d.count(), std::memory_order_relaxed);
    limit_s_.store(seconds, std::memory_order_relaxed);
    context_.store(contexts_.current, std::memory_order_relaxed);
    armed_.store(++generation_, std::memory_order_release);
    if (idle_.load(std::memory_order_acquire)) {
      std::lock_guard lock(mu_);
      cv_.notify_one();
    }
  }
  void disarm() noexcept { armed_.store(0, std::memory_order_release); }
  [[nodiscard]] QueryContexts& contexts() const noexcept { return contexts_; }
  // Prolog thread: whether the last '$aborted' came from the watchdog (and not from abort/0).
  void note_abort() noexcept { aborted_ = true; }
  bool take_abort() noexcept { return std::exchange(aborted_, false); }
  // 0: not expired; 1: expired (throw time_limit_exceeded); 2: expired for
  // more than kAbortAfter, i.e. the goal caught the exception and went on
  // (throw '$aborted', which catch/3 cannot swallow: it is re-thrown after
  // the recovery goal).
  [[nodiscard]] int stage() const noexcept {
    const auto a = armed_.load(std::memory_order_acquire);
    if (a == 0 || fired_.load(std::memory_order_acquire) != a) return 0;
    const auto since = clock::now().time_since_epoch() -
                       clock::duration(fired_at_.load(std::memory_order_acquire));
    return since > kAbortAfter ? 2 : 1;
  }

 private:
  void run() {
    std::unique_lock lock(mu_);
    auto last_armed = clock::now();
    while (!stop_) {
      const auto g = armed_.load(std::memory_order_acquire);
      const auto now = clock::now();
      if (g == 0) {
        if (now - last_armed > kIdleAfter) {  // sleep until the next arm()
          idle_.store(true, std::memory_order_release);
          cv_.wait(lock, [&] { return stop_ || armed_.load(std::memory_order_acquire) != 0; });
          idle_.store(false, std::memory_order_release);
          last_armed = clock::now();
        } else {
          cv_.wait_for(lock, kTick);
        }
        continue;
      }
      last_armed = now;
      const auto d = clock::duration(deadline_.load(std::memory_order_relaxed));
      if (armed_.load(std::memory_order_acquire) != g) continue;  // re-armed meanwhile
      if (now.time_since_epoch() >= d) {
        if (fired_.load(std::memory_order_relaxed) != g) {
          fired_at_.store(now.time_since_epoch().count(), std::memory_order_relaxed);
          fired_.store(g, std::memory_order_release);
        }
        PL_thread_raise(tid_, sig_);
        if (on_unresponsive_ && reported_ != g && now.time_since_epoch() >= d + grace_) {
          reported_ = g;
          report(g);
        }
        cv_.wait_for(lock, kTick);
      } else {
        cv_.wait_for(lock, std::min<clock::duration>(kTick, d - now.time_since_epoch()));
      }
    }
  }

  // Watchdog thread, holding mu_ (arm() takes it only to wake an idle watchdog).
  void report(std::uint64_t g) {
    const std::size_t ctx = context_.load(std::memory_order_relaxed);
    const double limit = limit_s_.load(std::memory_order_relaxed);
    Diagnostic d = contexts_.copy(ctx);
    if (armed_.load(std::memory_order_acquire) != g) return;  // it stopped meanwhile
    std::ostringstream msg;
    msg << "time limit of " << limit << " s exceeded";
    if (!d.message.empty()) msg << " " << d.message;
    msg << ", and the query has not stopped "
        << std::chrono::duration_cast<std::chrono::duration<double>>(grace_).count()
        << " s later (a long built-in call, or code that intercepts the time-limit exception)";
    d.severity = Diagnostic::Severity::error;
    d.kind = ErrorKind::time_limit;
    d.message = msg.str();
    try {
      on_unresponsive_(d);
    } catch (...) {  // a handler that throws must not end the watchdog thread
    }
  }

  const int tid_;
  const int sig_;
  QueryContexts& contexts_;
  const std::function<void(const Diagnostic&)> on_unresponsive_;
  const clock::duration grace_;
  std::uint64_t reported_ = 0;    // watchdog thread only
  bool aborted_ = false;          // Prolog thread only
  std::uint64_t generation_ = 0;  // written by the Prolog thread only
  std::atomic<std::size_t> context_{0};
  std::atomic<double> limit_s_{0};
  std::atomic<std::uint64_t> armed_{0};
  std::atomic<std::uint64_t> fired_{0};
  std::atomic<clock::rep> deadline_{0};
  std::atomic<clock::rep> fired_at_{0};
  std::atomic<bool> idle_{false};
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;  // last: started after the other members exist
};

Watchdog* g_watchdog = nullptr;

// Foreign predicates in module rmdp_kb_rt (PL_FA_VARARGS signature).
foreign_t pl_arm(term_t a0, int /*arity*/, void* /*ctx*/) {
  double secs = 0;
  if (!PL_get_float(a0, &secs)) return PL_type_error("float", a0);
  if (g_watchdog != nullptr) g_watchdog->arm(secs);
  return TRUE;
}
foreign_t pl_disarm(term_t, int, void*) {
  if (g_watchdog != nullptr) g_watchdog->disarm();
  return TRUE;
}
// rmdp_note_directive(+File, +Line): the goal directive about to run, for the
// watchdog's report.
foreign_t pl_note_directive(term_t a0, int, void*) {
  if (g_watchdog != nullptr) {
    SourceLocation where{text_of(a0), int_of(a0 + 1), 0};
    g_watchdog->contexts().set_adhoc("in a directive", std::move(where));
  }
  return TRUE;
}

// rmdp_too_deep(+Term, -Max): Term is nested more than Max levels deep.
foreign_t pl_too_deep(term_t a0, int, void*) {
  return too_deep(a0, kMaxNesting) && PL_unify_integer(a0 + 1, kMaxNesting);
}
foreign_t pl_timeout_stage(term_t a0, int, void*) {
  const int stage = g_watchdog != nullptr ? g_watchdog->stage() : 0;
  if (stage == 2) g_watchdog->note_abort();  // the handler is about to throw '$aborted'
  return PL_unify_integer(a0, stage);
}

}  // namespace
}  // namespace detail

// ============================================================== Impl

struct Engine::Impl {
  EngineOptions options;
  std::thread::id owner;
  std::vector<std::string> argv_storage;  // PL_initialise keeps pointers into argv
  std::vector<char*> argv;

  // cached predicate handles (PL_predicate does a lookup; cache once)
  predicate_t p_consult = nullptr, p_declare = nullptr, p_unload = nullptr, p_text_query = nullptr,
              p_prepare = nullptr, p_run_goal = nullptr, p_prepare_state = nullptr,
              p_eval_state = nullptr;
  // cached atoms/functors
  atom_t a_ok = 0, a_error = 0, a_inf = 0, a_aborted = 0;
  functor_t f_src3 = 0, f_ok1 = 0, f_ok2 = 0, f_error1 = 0, f_error5 = 0, f_slash2 = 0;

  std::unordered_map<std::string, atom_t> module_atoms;       // registered
  std::unordered_set<atom_t> registered;                      // atoms we hold a reference to
  std::unordered_map<atom_t, std::string> names;              // Symbol -> UTF-8 text
  std::unordered_map<atom_t, SourceLocation> module_sources;  // first source of each KB
  detail::QueryContexts contexts;                             // outlives the watchdog
  std::unique_ptr<detail::Watchdog> watchdog;

  explicit Impl(const EngineOptions& o) : options(o), owner(std::this_thread::get_id()) {
    detail::check_options(options);
    if (PL_is_initialised(nullptr, nullptr))
      throw std::logic_error("rmdp::kb: SWI-Prolog is already initialised in this process");
    std::string program = options.program;
    if (program.empty()) program = RMDP_SWIPL_EXECUTABLE;
    if (program.empty()) program = "rmdp";
    // Unknown options make PL_initialise print usage and exit(1): only fixed options here.
    argv_storage = {program,
                    "-q",                    // no informational messages
                    "--no-packs",            // do not attach ~/.local/share/swi-prolog/pack add-ons
                    "-f",           "none",  // do not load the user's init.pl
                    "--no-signals",          // leave SIGINT/SIGSEGV/... to the application
                    "--no-tty"};             // do not touch the terminal
    for (auto& s : argv_storage) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (!PL_initialise(static_cast<int>(argv.size() - 1), argv.data()))
      throw std::runtime_error(
          "rmdp::kb: PL_initialise failed (is the SWI-Prolog home installed?)");
    load_runtime();
    install_watchdog();

    a_ok = PL_new_atom("ok");
    a_error = PL_new_atom("error");
    a_inf = PL_new_atom("inf");
    a_aborted = PL_new_atom("$aborted");
    f_src3 = PL_new_functor(PL_new_atom("src"), 3);
    f_ok1 = PL_new_functor(a_ok, 1);
    f_ok2 = PL_new_functor(a_ok, 2);
    f_error1 = PL_new_functor(a_error, 1);
    f_error5 = PL_new_functor(a_error, 5);
    f_slash2 = PL_new_functor(PL_new_atom("/"), 2);
    const char* rt = "rmdp_kb_rt";
    p_consult = PL_predicate("consult_sources", 5, rt);
    p_declare = PL_predicate("declare_dynamic", 3, rt);
    p_unload = PL_predicate("unload_kb", 1, rt);
    p_text_query = PL_predicate("run_text_query", 6, rt);
    p_prepare = PL_predicate("prepare_query", 6, rt);
    p_run_goal = PL_predicate("run_goal", 8, rt);
    p_prepare_state = PL_predicate("prepare_state", 4, rt);
    p_eval_state = PL_predicate("eval_state", 7, rt);

    detail::ForeignFrame frame;
    term_t a = PL_new_term_ref();
    detail::check(PL_put_int64(a, static_cast<int64_t>(options.stack_limit_bytes)), "PL_put_int64");
    call(PL_predicate("rt_init", 1, rt), a, "rt_init/1");
    if (!options.check_sandbox)
      call(PL_predicate("rt_skip_sandbox", 0, rt), a, "rt_skip_sandbox/0");
    // KB code cannot table (table/1 is refused), but tables live outside the
    // stacks: bound them by the stack limit rather than SWI-Prolog's 1 GB.
    const auto table_space = static_cast<intptr_t>(options.stack_limit_bytes);
    detail::check(PL_set_prolog_flag("table_space", PL_INTEGER, table_space), "table_space");
    detail::check(PL_set_prolog_flag("shared_table_space", PL_INTEGER, table_space),
                  "shared_table_space");
  }

  ~Impl() {
    detail::g_watchdog = nullptr;
    watchdog.reset();
    // Only the owning thread may clean up; at exit from another thread we leak.
    if (std::this_thread::get_id() == owner) PL_cleanup(0);
  }

  void install_watchdog() {
    const char* rt = "rmdp_kb_rt";
    detail::check(PL_register_foreign_in_module(
                      rt, "rmdp_arm", 1, reinterpret_cast<void*>(&detail::pl_arm), PL_FA_VARARGS),
                  "register rmdp_arm/1");
    detail::check(
        PL_register_foreign_in_module(rt, "rmdp_disarm", 0,
                                      reinterpret_cast<void*>(&detail::pl_disarm), PL_FA_VARARGS),
        "register rmdp_disarm/0");
    detail::check(
        PL_register_foreign_in_module(rt, "rmdp_too_deep", 2,
                                      reinterpret_cast<void*>(&detail::pl_too_deep), PL_FA_VARARGS),
        "register rmdp_too_deep/2");
    detail::check(PL_register_foreign_in_module(rt, "rmdp_note_directive", 2,
                                                reinterpret_cast<void*>(&detail::pl_note_directive),
                                                PL_FA_VARARGS),
                  "register rmdp_note_directive/2");
    detail::check(PL_register_foreign_in_module(rt, "rmdp_timeout_stage", 1,
                                                reinterpret_cast<void*>(&detail::pl_timeout_stage),
                                                PL_FA_VARARGS),
                  "register rmdp_timeout_stage/1");
    // A Prolog-only signal (number > 32, no OS signal involved) handled
    // synchronously by a Prolog predicate.
    pl_sigaction_t act{};
    act.sa_predicate = PL_predicate("on_timeout", 1, rt);
    act.sa_flags = PLSIG_SYNC;
    const int sig = PL_sigaction(0, &act, nullptr);
    if (sig <= 0) throw std::runtime_error("rmdp::kb: PL_sigaction could not allocate a signal");
    watchdog = std::make_unique<detail::Watchdog>(
        PL_thread_self(), sig, contexts, options.on_unresponsive, options.unresponsive_after);
    detail::g_watchdog = watchdog.get();
  }

  void load_runtime() {
    detail::ForeignFrame frame;
    term_t goal = PL_new_term_ref();
    detail::check(PL_chars_to_term("T-setup_call_cleanup(open_string(T, S),"
                                   "  load_files(rmdp_kb_rt, [stream(S), silent(true)]), close(S))",
                                   goal),
                  "PL_chars_to_term");
    term_t text = detail::arg(goal, 1);
    term_t call_goal = detail::arg(goal, 2);
    term_t t = PL_new_term_ref();
    detail::put_text(t, detail::kRuntimeSource);
    detail::check(PL_unify(text, t), "PL_unify");
    call(PL_predicate("call", 1, "system"), call_goal, "loading kb_runtime.pl");
  }

  void check_thread() const {
    if (std::this_thread::get_id() != owner)
      throw std::logic_error(
          "rmdp::kb::Engine used from a thread other than the one that created it");
  }

  // Call a runtime predicate.  The runtime catches everything, so a Prolog
  // exception here is an internal error -- except '$aborted', which the
  // watchdog throws when a goal swallowed time_limit_exceeded (catch/3
  // re-throws '$aborted' after running the recovery goal).
  bool call(predicate_t pred, term_t args, const char* what, std::string_view goal = {},
            double tl = 0) {
    record_t ex = nullptr;
    bool ok = false;
    {
      detail::OpenQuery q(pred, args);
      ok = q.next();
      if (!ok) {
        if (term_t e = q.exception()) ex = PL_record(e);  // survive closing the query
      }
    }
    if (ex != nullptr) {
      std::unique_ptr<std::remove_pointer_t<record_t>, detail::RecordDeleter> guard(ex);
      term_t e = PL_new_term_ref();
      atom_t a = 0;
      if (PL_recorded(ex, e) && PL_get_atom(e, &a) && a == a_aborted) {
        Diagnostic context = contexts.copy(contexts.current);
        if (context.message.empty()) context.message = "in `" + std::string(goal) + "`";
        std::ostringstream msg;
        if (watchdog != nullptr && watchdog->take_abort()) {
          msg << "time limit of " << tl << " s exceeded " << context.message
              << "; the goal intercepted the time-limit exception and was aborted";
          throw LimitExceeded(ErrorKind::time_limit,
                              detail::one_diag(ErrorKind::time_limit, msg.str(), context.where));
        }
        msg << "abort/0 was called " << context.message;
        throw QueryError(ErrorKind::runtime,
                         detail::one_diag(ErrorKind::runtime, msg.str(), context.where));
      }
      detail::throw_internal(std::string(what) + ": " + detail::writeq_of(e));
    }
    return ok;
  }

  atom_t module_atom(std::string_view m) {
    if (m.empty()) throw std::invalid_argument("rmdp::kb: empty module name");
    auto it = module_atoms.find(std::string(m));
    if (it != module_atoms.end()) return it->second;
    atom_t a = PL_new_atom_mbchars(REP_UTF8, m.size(), m.data());
    module_atoms.emplace(std::string(m), a);
    return a;
  }

  double time_limit_s(const QueryOptions& o) const {
    return static_cast<double>(o.time_limit.value_or(options.time_limit).count()) / 1000.0;
  }
  int64_t stack_limit(const QueryOptions& o) const {
    return static_cast<int64_t>(o.stack_limit_bytes.value_or(options.stack_limit_bytes));
  }
  void put_max(term_t t, const QueryOptions& o) const {
    if (o.max_solutions == std::numeric_limits<std::size_t>::max())
      PL_put_atom(t, a_inf);
    else
      detail::check(PL_put_int64(t, static_cast<int64_t>(o.max_solutions)), "PL_put_int64");
  }
  void put_limits(term_t tl, term_t sl, const QueryOptions& o) const {
    detail::check_options(o);
    detail::check(PL_put_float(tl, time_limit_s(o)), "PL_put_float");
    detail::check(PL_put_int64(sl, stack_limit(o)), "PL_put_int64");
  }

  // Result = ok(X) -> X; error(...) -> throw
  term_t expect_ok1(term_t result) {
    if (PL_is_functor(result, f_ok1)) return detail::arg(result, 1);
    if (PL_is_functor(result, f_error5)) detail::throw_query_error(result);
    detail::throw_internal("unexpected runtime result " + detail::writeq_of(result));
  }

  void put_pi_list(term_t list, const std::vector<std::string>& pis) {
    term_t h = PL_new_term_ref();
    PL_put_nil(list);
    for (auto it = pis.rbegin(); it != pis.rend(); ++it) {
      const auto slash = it->rfind('/');
      int arity = -1;
      if (slash != std::string::npos && slash > 0 && slash + 1 < it->size()) {
        try {
          std::size_t used = 0;
          arity = std::stoi(it->substr(slash + 1), &used);
          if (used != it->size() - slash - 1) arity = -1;
        } catch (const std::exception&) {
          arity = -1;
        }
      }
      if (arity < 0)
        throw Error(ErrorKind::usage,
                    detail::one_diag(ErrorKind::usage,
                                     "not a predicate indicator (name/arity): '" + *it + "'"));
      term_t n = PL_new_term_ref(), a = PL_new_term_ref();
      detail::put_text(n, std::string_view(*it).substr(0, slash), PL_ATOM);
      detail::check(PL_put_integer(a, arity), "PL_put_integer");
      detail::check(PL_cons_functor(h, f_slash2, n, a), "PL_cons_functor");
      detail::check(PL_cons_list(list, h, list), "PL_cons_list");
    }
  }

  // Where a KB's text came from (its first source), for reports that have no better place.
  SourceLocation source_of(std::string_view module) {
    auto it = module_sources.find(module_atom(module));
    return it == module_sources.end() ? SourceLocation{} : SourceLocation{it->second.file, 0, 0};
  }

  Symbol adopt(atom_t a) {  // keep `a` alive for the engine's lifetime
    if (registered.insert(a).second) PL_register_atom(a);
    return Engine::make_symbol(a);
  }
};

// ============================================================== Engine

namespace {
std::mutex g_instance_mutex;
std::unique_ptr<Engine>& instance_holder() {
  static std::unique_ptr<Engine> holder;  // destroyed at exit -> PL_cleanup
  return holder;
}
}  // namespace

Engine& Engine::instance() {
  std::lock_guard lock(g_instance_mutex);
  auto& h = instance_holder();
  if (!h) {
    h.reset(new Engine(EngineOptions{}));
    detail::g_engine_alive = true;
  }
  return *h;
}

Engine& Engine::initialise(const EngineOptions& options) {
  std::lock_guard lock(g_instance_mutex);
  auto& h = instance_holder();
  if (h) throw std::logic_error("rmdp::kb::Engine::initialise: the engine already exists");
  h.reset(new Engine(options));
  detail::g_engine_alive = true;
  return *h;
}

bool Engine::prolog_initialised() noexcept {
  return PL_is_initialised(nullptr, nullptr) != 0;
}

Engine::Engine(const EngineOptions& options) : impl_(std::make_unique<Impl>(options)) {}

Engine::~Engine() {
  detail::g_engine_alive = false;
}

const EngineOptions& Engine::options() const noexcept {
  return impl_->options;
}

Symbol Engine::make_symbol(std::uintptr_t handle) {
  return Symbol(handle);
}

std::vector<Diagnostic> Engine::consult(std::string_view module, std::span<const Source> sources,
                                        const QueryOptions& opts) {
  Impl& I = *impl_;
  I.check_thread();
  std::vector<Diagnostic> too_deep;
  for (const Source& src : sources)
    if (const auto at = detail::bracket_excess(src.text)) {
      SourceLocation where{std::string(src.name), src.first_line - 1 + at->line, at->column};
      auto d =
          detail::one_diag(ErrorKind::syntax, detail::nesting_message("text"), std::move(where));
      too_deep.push_back(std::move(d.front()));
    }
  if (!too_deep.empty()) throw ConsultError(ErrorKind::syntax, std::move(too_deep));
  if (!sources.empty())
    I.module_sources.emplace(I.module_atom(module),
                             SourceLocation{std::string(sources.front().name), 0, 0});
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(5);
  PL_put_atom(a, I.module_atom(module));
  PL_put_nil(a + 1);
  term_t t = PL_new_term_ref(), f = PL_new_term_ref(), n = PL_new_term_ref(), s = PL_new_term_ref();
  for (auto it = sources.rbegin(); it != sources.rend(); ++it) {
    detail::put_text(t, it->text);
    detail::put_text(f, it->name);
    detail::check(PL_put_integer(n, it->first_line), "PL_put_integer");
    detail::check(PL_cons_functor(s, I.f_src3, t, f, n), "PL_cons_functor");
    detail::check(PL_cons_list(a + 1, s, a + 1), "PL_cons_list");
  }
  I.put_limits(a + 2, a + 3, opts);
  I.contexts.set_adhoc("while loading the knowledge base", I.source_of(module));
  if (!I.call(I.p_consult, a, "consult_sources/5", "directive", I.time_limit_s(opts)))
    detail::throw_internal("consult_sources/5 failed");
  std::vector<Diagnostic> diags;
  detail::for_each_element(detail::arg(a + 4, 1),
                           [&](term_t d) { diags.push_back(detail::diag_of(d)); });
  if (PL_is_functor(a + 4, I.f_ok1)) return diags;
  const ErrorKind k = diags.empty() ? ErrorKind::load : diags.front().kind;
  throw ConsultError(k, std::move(diags));
}

std::vector<Diagnostic> Engine::consult(std::string_view module, std::string_view text,
                                        std::string_view source_name, int first_line,
                                        const QueryOptions& opts) {
  const Source src{text, source_name, first_line};
  return consult(module, std::span<const Source>(&src, 1), opts);
}

void Engine::declare_dynamic(std::string_view module, const std::vector<std::string>& indicators) {
  Impl& I = *impl_;
  I.check_thread();
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(3);
  PL_put_atom(a, I.module_atom(module));
  I.put_pi_list(a + 1, indicators);
  if (!I.call(I.p_declare, a, "declare_dynamic/3"))
    detail::throw_internal("declare_dynamic/3 failed");
  if (PL_is_functor(a + 2, I.f_error1)) {
    std::vector<Diagnostic> diags;
    detail::for_each_element(detail::arg(a + 2, 1),
                             [&](term_t d) { diags.push_back(detail::diag_of(d)); });
    throw Error(ErrorKind::usage, std::move(diags));
  }
}

void Engine::unload(std::string_view module) {
  Impl& I = *impl_;
  I.check_thread();
  detail::ForeignFrame frame;
  term_t a = PL_new_term_ref();
  PL_put_atom(a, I.module_atom(module));
  I.call(I.p_unload, a, "unload_kb/1");
}

Solutions Engine::query_all(std::string_view module, std::string_view goal,
                            const QueryOptions& opts) {
  Impl& I = *impl_;
  I.check_thread();
  detail::check_query_nesting(goal);
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(6);
  PL_put_atom(a, I.module_atom(module));
  detail::put_text(a + 1, goal);
  I.put_max(a + 2, opts);
  I.put_limits(a + 3, a + 4, opts);
  I.contexts.set_adhoc("in `" + std::string(goal) + "`", I.source_of(module));
  if (!I.call(I.p_text_query, a, "run_text_query/6", goal, I.time_limit_s(opts)))
    detail::throw_internal("run_text_query/6 failed");
  term_t r = a + 5;
  if (PL_is_functor(r, I.f_ok2)) return detail::rows_of(detail::arg(r, 1), detail::arg(r, 2));
  if (PL_is_functor(r, I.f_error5)) detail::throw_query_error(r);
  detail::throw_internal("unexpected result " + detail::writeq_of(r));
}

bool Engine::succeeds(std::string_view module, std::string_view goal, const QueryOptions& opts) {
  QueryOptions o = opts;
  o.max_solutions = 1;
  return !query_all(module, goal, o).empty();
}

PreparedQuery Engine::prepare(std::string_view module, std::string_view goal,
                              std::vector<std::string> parameters) {
  Impl& I = *impl_;
  I.check_thread();
  detail::check_query_nesting(goal);
  detail::ForeignFrame frame;
  // Parsing and checking the text run under the engine's default limits.
  const QueryOptions defaults;
  term_t a = PL_new_term_refs(6);
  PL_put_atom(a, I.module_atom(module));
  detail::put_text(a + 1, goal);
  PL_put_nil(a + 2);
  I.put_limits(a + 3, a + 4, defaults);
  term_t p = PL_new_term_ref();
  for (auto it = parameters.rbegin(); it != parameters.rend(); ++it) {
    detail::put_text(p, *it, PL_ATOM);
    detail::check(PL_cons_list(a + 2, p, a + 2), "PL_cons_list");
  }
  I.contexts.set_adhoc("in `" + std::string(goal) + "`", I.source_of(module));
  if (!I.call(I.p_prepare, a, "prepare_query/6", goal, I.time_limit_s(defaults)))
    detail::throw_internal("prepare_query/6 failed");
  term_t q = I.expect_ok1(a + 5);  // q(Goal, OutVars, ParamVars, OutNames)
  std::vector<std::string> vars;
  detail::for_each_element(detail::arg(q, 4),
                           [&](term_t n) { vars.push_back(detail::text_of(n)); });
  record_t rec = PL_record(q);
  PreparedQuery out(*this, I.module_atom(module), rec, std::move(vars), parameters.size(),
                    std::string(goal));
  out.context_ = I.contexts.add("in `" + std::string(goal) + "`", I.source_of(module));
  return out;
}

StateQuery Engine::state_query(std::string_view module, const std::vector<std::string>& fluents,
                               const std::vector<std::string>& derived) {
  Impl& I = *impl_;
  I.check_thread();
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(4);
  PL_put_atom(a, I.module_atom(module));
  I.put_pi_list(a + 1, fluents);
  I.put_pi_list(a + 2, derived);
  if (!I.call(I.p_prepare_state, a, "prepare_state/4"))
    detail::throw_internal("prepare_state/4 failed");
  if (PL_is_functor(a + 3, I.f_error5)) detail::throw_query_error(a + 3);
  if (!PL_is_functor(a + 3, I.f_ok2))
    detail::throw_internal("prepare_state/4: " + detail::writeq_of(a + 3));
  std::vector<StateQuery::Fluent> fl;
  detail::for_each_element(detail::arg(a + 3, 1), [&](term_t h) {
    atom_t n = 0;
    size_t ar = 0;
    detail::check(PL_get_name_arity(h, &n, &ar), "PL_get_name_arity");
    I.adopt(n);
    fl.push_back(StateQuery::Fluent{n, ar, PL_new_functor(n, ar)});
  });
  term_t s = PL_new_term_ref();
  detail::check(PL_cons_functor(s, PL_new_functor(PL_new_atom("s"), 2), detail::arg(a + 3, 1),
                                detail::arg(a + 3, 2)),
                "PL_cons_functor");
  StateQuery out(*this, I.module_atom(module), PL_record(s), std::move(fl));
  out.context_ = I.contexts.add("while evaluating a state", I.source_of(module));
  return out;
}

Symbol Engine::symbol(std::string_view name) {
  Impl& I = *impl_;
  I.check_thread();
  atom_t a = PL_new_atom_mbchars(REP_UTF8, name.size(), name.data());  // +1 reference
  if (!I.registered.insert(a).second) PL_unregister_atom(a);           // already held
  return Symbol(a);
}

const std::string& Engine::name(Symbol s) {
  Impl& I = *impl_;
  I.check_thread();
  auto it = I.names.find(s.handle());
  if (it != I.names.end()) return it->second;
  detail::StringsMark mark;
  size_t len = 0;
  char* txt = nullptr;
  if (!PL_atom_mbchars(s.handle(), &len, &txt, REP_UTF8 | BUF_DISCARDABLE))
    throw std::invalid_argument("rmdp::kb: invalid symbol");
  return I.names.emplace(s.handle(), std::string(txt, len)).first->second;
}

std::string Engine::to_string(const GroundAtom& atom) {
  std::string out = Value::atom(name(atom.predicate)).to_string();
  if (atom.args.empty()) return out;
  out += '(';
  for (std::size_t i = 0; i < atom.args.size(); ++i) {
    if (i) out += ", ";
    const Constant& c = atom.args[i];
    out +=
        c.is_integer() ? std::to_string(c.as_integer()) : Value::atom(name(c.symbol())).to_string();
  }
  out += ')';
  return out;
}

// ============================================================== PreparedQuery

PreparedQuery::PreparedQuery(Engine& engine, std::uintptr_t module, void* record,
                             std::vector<std::string> variables, std::size_t n_parameters,
                             std::string text)
    : engine_(&engine),
      module_(module),
      record_(record),
      variables_(std::move(variables)),
      n_parameters_(n_parameters),
      text_(std::move(text)) {}

PreparedQuery::PreparedQuery(PreparedQuery&& o) noexcept
    : engine_(o.engine_),
      module_(o.module_),
      record_(std::exchange(o.record_, nullptr)),
      variables_(std::move(o.variables_)),
      n_parameters_(o.n_parameters_),
      text_(std::move(o.text_)),
      context_(o.context_) {}

PreparedQuery& PreparedQuery::operator=(PreparedQuery&& o) noexcept {
  if (this != &o) {
    this->~PreparedQuery();
    new (this) PreparedQuery(std::move(o));
  }
  return *this;
}

PreparedQuery::~PreparedQuery() {
  if (record_ != nullptr && detail::g_engine_alive &&
      std::this_thread::get_id() == engine_->impl_->owner)
    PL_erase(static_cast<record_t>(record_));
}

Solutions PreparedQuery::all(std::span<const Value> arguments, const QueryOptions& opts) {
  if (record_ == nullptr) throw std::logic_error("rmdp::kb::PreparedQuery: moved-from object");
  Engine::Impl& I = *engine_->impl_;
  I.check_thread();
  if (arguments.size() != n_parameters_)
    throw std::invalid_argument("rmdp::kb::PreparedQuery: expected " +
                                std::to_string(n_parameters_) + " arguments, got " +
                                std::to_string(arguments.size()));
  detail::ForeignFrame frame;
  term_t q = PL_new_term_ref();
  detail::check(PL_recorded(static_cast<record_t>(record_), q), "PL_recorded");
  term_t a = PL_new_term_refs(8);
  PL_put_atom(a, module_);
  detail::put_text(a + 1, text_);
  detail::check(PL_get_arg(1, q, a + 2), "PL_get_arg");
  detail::check(PL_get_arg(2, q, a + 3), "PL_get_arg");
  std::size_t i = 0;
  term_t v = PL_new_term_ref();
  detail::for_each_element(detail::arg(q, 3), [&](term_t param) {
    detail::put_value(v, arguments[i++]);
    detail::check(PL_unify(param, v), "PL_unify");
  });
  I.put_max(a + 4, opts);
  I.put_limits(a + 5, a + 6, opts);
  I.contexts.current = context_;
  if (!I.call(I.p_run_goal, a, "run_goal/8", text_, I.time_limit_s(opts)))
    detail::throw_internal("run_goal/8 failed");
  term_t rows = I.expect_ok1(a + 7);
  term_t names = PL_new_term_ref();
  detail::check(PL_get_arg(4, q, names), "PL_get_arg");
  return detail::rows_of(names, rows);
}

bool PreparedQuery::succeeds(std::span<const Value> arguments, const QueryOptions& opts) {
  QueryOptions o = opts;
  o.max_solutions = 1;
  return !all(arguments, o).empty();
}

// ============================================================== StateQuery

StateQuery::StateQuery(Engine& engine, std::uintptr_t module, void* record,
                       std::vector<Fluent> fluents)
    : engine_(&engine), module_(module), record_(record), fluents_(std::move(fluents)) {}

StateQuery::StateQuery(StateQuery&& o) noexcept
    : engine_(o.engine_),
      module_(o.module_),
      record_(std::exchange(o.record_, nullptr)),
      fluents_(std::move(o.fluents_)),
      context_(o.context_) {}

StateQuery& StateQuery::operator=(StateQuery&& o) noexcept {
  if (this != &o) {
    this->~StateQuery();
    new (this) StateQuery(std::move(o));
  }
  return *this;
}

StateQuery::~StateQuery() {
  if (record_ != nullptr && detail::g_engine_alive &&
      std::this_thread::get_id() == engine_->impl_->owner)
    PL_erase(static_cast<record_t>(record_));
}

std::vector<GroundAtom> StateQuery::evaluate(std::span<const GroundAtom> state,
                                             const QueryOptions& opts) {
  std::vector<GroundAtom> out;
  evaluate(state, out, opts);
  return out;
}

void StateQuery::evaluate(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                          const QueryOptions& opts) {
  evaluate_into(state, out, nullptr, opts);
}

void StateQuery::evaluate(std::span<const GroundAtom> state, std::vector<GroundAtom>& atoms,
                          std::vector<Value>& terms, const QueryOptions& opts) {
  evaluate_into(state, atoms, &terms, opts);
}

void StateQuery::evaluate_into(std::span<const GroundAtom> state, std::vector<GroundAtom>& out,
                               std::vector<Value>* terms, const QueryOptions& opts) {
  if (terms) terms->clear();
  if (record_ == nullptr) throw std::logic_error("rmdp::kb::StateQuery: moved-from object");
  Engine::Impl& I = *engine_->impl_;
  I.check_thread();
  out.clear();
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(7);
  PL_put_atom(a, module_);

  // Facts list, built back to front with one scratch argument block.
  std::size_t max_arity = 0;
  for (const auto& f : state) max_arity = std::max(max_arity, f.args.size());
  term_t av = PL_new_term_refs(static_cast<int>(std::max<std::size_t>(max_arity, 1)));
  term_t fact = PL_new_term_ref();
  PL_put_nil(a + 1);
  for (auto it = state.rbegin(); it != state.rend(); ++it) {
    const Fluent* fl = nullptr;  // few fluents: linear search beats hashing
    for (const Fluent& f : fluents_)
      if (f.name == it->predicate.handle() && f.arity == it->args.size()) fl = &f;
    if (fl == nullptr)
      throw std::invalid_argument("rmdp::kb::StateQuery: " + engine_->to_string(*it) +
                                  " is not an atom of a declared fluent");
    for (std::size_t i = 0; i < it->args.size(); ++i) {
      const Constant& c = it->args[i];
      if (c.is_symbol())
        PL_put_atom(av + i, c.symbol().handle());
      else
        detail::check(PL_put_int64(av + i, c.as_integer()), "PL_put_int64");
    }
    if (fl->arity == 0)
      PL_put_atom(fact, fl->name);
    else
      detail::check(PL_cons_functor_v(fact, fl->functor, av), "PL_cons_functor_v");
    detail::check(PL_cons_list(a + 1, fact, a + 1), "PL_cons_list");
  }

  term_t s = PL_new_term_ref();
  detail::check(PL_recorded(static_cast<record_t>(record_), s), "PL_recorded");
  detail::check(PL_get_arg(1, s, a + 2), "PL_get_arg");
  detail::check(PL_get_arg(2, s, a + 3), "PL_get_arg");
  I.put_limits(a + 4, a + 5, opts);
  I.contexts.current = context_;
  if (!I.call(I.p_eval_state, a, "eval_state/7", "state query", I.time_limit_s(opts)))
    detail::throw_internal("eval_state/7 failed");
  term_t atoms = I.expect_ok1(a + 6);

  term_t x = PL_new_term_ref();
  detail::for_each_element(atoms, [&](term_t t) {
    atom_t name = 0;
    size_t arity = 0;
    if (terms && !detail::is_flat_ground(t)) {
      terms->push_back(detail::value_of(t, 0));
      return;
    }
    if (!PL_get_name_arity(t, &name, &arity))
      throw QueryError(ErrorKind::runtime,
                       detail::one_diag(ErrorKind::runtime,
                                        "derived result is not an atom: " + detail::writeq_of(t)));
    GroundAtom g{I.adopt(name), {}};
    g.args.reserve(arity);
    for (size_t i = 1; i <= arity; ++i) {
      detail::check(PL_get_arg(i, t, x), "PL_get_arg");
      atom_t av_atom = 0;
      int64_t iv = 0;
      if (PL_get_atom(x, &av_atom))
        g.args.emplace_back(I.adopt(av_atom));
      else if (PL_is_integer(x) && PL_get_int64(x, &iv))
        g.args.push_back(Constant::integer(iv));
      else
        throw QueryError(
            ErrorKind::runtime,
            detail::one_diag(ErrorKind::runtime,
                             "derived atom is not flat and ground: " + detail::writeq_of(t)));
    }
    out.push_back(std::move(g));
  });
}

// ============================================================== limits

void validate(const EngineOptions& options) {
  detail::check_options(options);
}
void validate(const QueryOptions& options) {
  detail::check_options(options);
}

// ============================================================== values & errors

std::string_view to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::syntax:
      return "syntax error";
    case ErrorKind::sandbox:
      return "sandbox violation";
    case ErrorKind::load:
      return "load error";
    case ErrorKind::runtime:
      return "runtime error";
    case ErrorKind::time_limit:
      return "time limit exceeded";
    case ErrorKind::stack_limit:
      return "stack limit exceeded";
    case ErrorKind::usage:
      return "usage error";
  }
  return "error";
}

std::string Diagnostic::to_string() const {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out += ':' + std::to_string(where.line);
      if (where.column > 0) out += ':' + std::to_string(where.column);
    }
    out += ": ";
  }
  out += severity == Severity::warning ? "warning: " : "error: ";
  out += message;
  return out;
}

namespace {
std::string join(const std::vector<Diagnostic>& d) {
  std::string out;
  for (const auto& x : d) {
    if (!out.empty()) out += '\n';
    out += x.to_string();
  }
  return out.empty() ? std::string("rmdp::kb error") : out;
}
}  // namespace

Error::Error(ErrorKind kind, std::vector<Diagnostic> diagnostics)
    : rmdp::Error(join(diagnostics)), kind_(kind), diags_(std::move(diagnostics)) {}

const SourceLocation& Error::where() const noexcept {
  static const SourceLocation none{};
  return diags_.empty() ? none : diags_.front().where;
}

Value Value::integer(std::int64_t v) {
  Value x;
  x.kind_ = Kind::integer;
  x.int_ = v;
  return x;
}
Value Value::floating(double v) {
  Value x;
  x.kind_ = Kind::floating;
  x.float_ = v;
  return x;
}
Value Value::atom(std::string name) {
  Value x;
  x.kind_ = Kind::atom;
  x.text_ = std::move(name);
  return x;
}
Value Value::string(std::string text) {
  Value x;
  x.kind_ = Kind::string;
  x.text_ = std::move(text);
  return x;
}
Value Value::list(std::vector<Value> elements) {
  Value x;
  x.kind_ = Kind::list;
  x.args_ = std::move(elements);
  return x;
}
Value Value::compound(std::string functor, std::vector<Value> args) {
  Value x;
  x.kind_ = Kind::compound;
  x.text_ = std::move(functor);
  x.args_ = std::move(args);
  return x;
}

std::int64_t Value::as_integer() const {
  if (kind_ != Kind::integer)
    throw std::logic_error("rmdp::kb::Value: not an integer: " + to_string());
  return int_;
}
double Value::as_floating() const {
  if (kind_ != Kind::floating)
    throw std::logic_error("rmdp::kb::Value: not a float: " + to_string());
  return float_;
}
const std::string& Value::name() const {
  if (kind_ != Kind::atom && kind_ != Kind::string && kind_ != Kind::compound)
    throw std::logic_error("rmdp::kb::Value: has no name: " + to_string());
  return text_;
}

namespace {
bool plain_atom(const std::string& s) {
  if (s.empty()) return false;
  if (s == "[]" || s == "{}" || s == "!" || s == ";" || s == ",") return s != ",";
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto alnum = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  };
  if (lower(s[0])) return std::all_of(s.begin(), s.end(), alnum);
  static const std::string symbol_chars = "+-*/\\^<>=~:.?@#&$";
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return symbol_chars.find(c) != std::string::npos; });
}
std::string quoted(const std::string& s, char q) {
  std::string out(1, q);
  for (char c : s) {
    if (c == q || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  out += q;
  return out;
}
}  // namespace

std::string Value::to_string() const {
  switch (kind_) {
    case Kind::variable:
      return "_";
    case Kind::integer:
      return std::to_string(int_);
    case Kind::floating: {
      std::ostringstream os;
      os.precision(15);
      os << float_;
      std::string s = os.str();
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      return s;
    }
    case Kind::atom:
      return plain_atom(text_) ? text_ : quoted(text_, '\'');
    case Kind::string:
      return quoted(text_, '"');
    case Kind::list:
    case Kind::compound: {
      std::string out =
          kind_ == Kind::list ? "[" : (plain_atom(text_) ? text_ : quoted(text_, '\'')) + "(";
      for (std::size_t i = 0; i < args_.size(); ++i) {
        if (i) out += ", ";
        out += args_[i].to_string();
      }
      out += kind_ == Kind::list ? "]" : ")";
      return out;
    }
  }
  return "?";
}

const Value& Solutions::at(std::size_t row, std::string_view variable) const {
  const auto it = std::find(variables.begin(), variables.end(), variable);
  if (it == variables.end())
    throw std::out_of_range("rmdp::kb::Solutions: no variable " + std::string(variable));
  return rows.at(row).at(static_cast<std::size_t>(it - variables.begin()));
}

}  // namespace rmdp::kb
