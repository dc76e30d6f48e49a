// The Prolog side of rmdp::kb::Engine.  See engine_impl.hpp.
#include "engine_impl.hpp"

#include <atomic>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "diagnostics.hpp"
#include "nesting.hpp"
#include "prolog_guards.hpp"
#include "terms.hpp"

#ifndef RMDP_SWIPL_EXECUTABLE
#define RMDP_SWIPL_EXECUTABLE ""
#endif

namespace rmdp::kb::detail {
namespace {

// The Prolog half of the engine (kb_runtime.pl), embedded at build time.
constexpr const char kRuntimeSource[] =
#include "kb_runtime_pl.inc"
    ;

constexpr const char* kRuntimeModule = "rmdp_kb_rt";

std::atomic<bool> g_engine_alive{false};
thread_local PrologThread* t_thread = nullptr;

}  // namespace

PrologThread* current_thread() noexcept {
  return t_thread;
}
void set_current_thread(PrologThread* t) noexcept {
  t_thread = t;
}

bool engine_alive() noexcept {
  return g_engine_alive;
}
void set_engine_alive(bool alive) noexcept {
  g_engine_alive = alive;
}

EngineImpl::EngineImpl(const EngineOptions& o) : options(o), owner(std::this_thread::get_id()) {
  validate(options);
  if (PL_is_initialised(nullptr, nullptr))
    throw std::logic_error("rmdp::kb: SWI-Prolog is already initialised in this process");
  start_prolog();
  main_thread.engine = this;
  main_thread.serial = ++serials;
  set_current_thread(&main_thread);
  load_runtime();
  watchdog = start_watchdog(contexts, options);
  main_thread.slot = current_slot();
  register_nesting_predicate();
  cache_handles();
  init_runtime();
}

EngineImpl::~EngineImpl() {
  pool.reset();  // the workers' Prolog engines go before the watchdog and Prolog itself
  stop_watchdog(watchdog);
  if (current_thread() == &main_thread) set_current_thread(nullptr);
  // Only the owning thread may clean up; at exit from another thread we leak.
  if (std::this_thread::get_id() == owner) PL_cleanup(0);
}

void EngineImpl::start_prolog() {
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
    throw std::runtime_error("rmdp::kb: PL_initialise failed (is the SWI-Prolog home installed?)");
}

void EngineImpl::load_runtime() {
  ForeignFrame frame;
  term_t goal = PL_new_term_ref();
  check(PL_chars_to_term("T-setup_call_cleanup(open_string(T, S),"
                         "  load_files(rmdp_kb_rt, [stream(S), silent(true)]), close(S))",
                         goal),
        "PL_chars_to_term");
  term_t text = arg(goal, 1);
  term_t call_goal = arg(goal, 2);
  term_t t = PL_new_term_ref();
  put_text(t, kRuntimeSource);
  check(PL_unify(text, t), "PL_unify");
  call(PL_predicate("call", 1, "system"), call_goal, "loading kb_runtime.pl");
}

void EngineImpl::cache_handles() {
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
  const char* rt = kRuntimeModule;
  p_consult = PL_predicate("consult_sources", 5, rt);
  p_declare = PL_predicate("declare_dynamic", 4, rt);
  p_unload = PL_predicate("unload_kb", 1, rt);
  p_text_query = PL_predicate("run_text_query", 6, rt);
  p_prepare = PL_predicate("prepare_query", 6, rt);
  p_run_goal = PL_predicate("run_goal", 8, rt);
  p_prepare_state = PL_predicate("prepare_state", 4, rt);
  p_eval_state = PL_predicate("eval_state", 7, rt);
  p_shared_fluents = PL_predicate("shared_fluents", 3, rt);
}

void EngineImpl::init_runtime() {
  ForeignFrame frame;
  term_t a = PL_new_term_ref();
  check(PL_put_int64(a, static_cast<int64_t>(options.stack_limit_bytes)), "PL_put_int64");
  call(PL_predicate("rt_init", 1, kRuntimeModule), a, "rt_init/1");
  if (!options.check_sandbox)
    call(PL_predicate("rt_skip_sandbox", 0, kRuntimeModule), a, "rt_skip_sandbox/0");
  init_table_space();
  const auto table_space = static_cast<intptr_t>(options.stack_limit_bytes);
  check(PL_set_prolog_flag("shared_table_space", PL_INTEGER, table_space), "shared_table_space");
}

// KB code cannot table (table/1 is refused), but tables live outside the
// stacks: bound them by the stack limit rather than SWI-Prolog's 1 GB.
// The flag is per thread.
void EngineImpl::init_table_space() {
  const auto table_space = static_cast<intptr_t>(options.stack_limit_bytes);
  check(PL_set_prolog_flag("table_space", PL_INTEGER, table_space), "table_space");
}

void EngineImpl::init_thread() {
  ForeignFrame frame;
  term_t a = PL_new_term_ref();
  check(PL_put_int64(a, static_cast<int64_t>(options.stack_limit_bytes)), "PL_put_int64");
  call(PL_predicate("rt_init", 1, kRuntimeModule), a, "rt_init/1");
  init_table_space();
}

PrologThread& EngineImpl::check_thread() const {
  PrologThread* t = current_thread();
  if (t == nullptr || t->engine != this)
    throw std::logic_error(
        "rmdp::kb::Engine used from a thread other than the one that created it "
        "(or a worker of Engine::parallel)");
  return *t;
}

void EngineImpl::check_main(const char* what) const {
  if (current_thread() != &main_thread || in_parallel.load())
    throw std::logic_error(std::string("rmdp::kb::Engine::") + what +
                           ": only the thread that created the engine may call it, and not "
                           "while Engine::parallel runs");
}

void EngineImpl::check_bound(std::uint64_t serial, const char* what) const {
  if (check_thread().serial != serial)
    throw std::logic_error(std::string("rmdp::kb::") + what +
                           " used on a thread other than the one that made it (objects made "
                           "inside Engine::parallel are bound to their worker's thread)");
}

void EngineImpl::set_adhoc(std::string_view text, SourceLocation where) {
  Watchdog::Slot& s = *check_thread().slot;
  contexts.set(s.adhoc, text, std::move(where));
  s.current = s.adhoc;
}

void EngineImpl::set_context(std::size_t context) {
  check_thread().slot->current = context;
}

bool EngineImpl::call(predicate_t pred, term_t args, const char* what, std::string_view goal,
                      double tl) {
  record_t ex = nullptr;
  bool ok = false;
  {
    OpenQuery q(pred, args);
    ok = q.next();
    if (!ok) {
      if (term_t e = q.exception()) ex = PL_record(e);  // survive closing the query
    }
  }
  if (ex != nullptr) {
    std::unique_ptr<std::remove_pointer_t<record_t>, RecordDeleter> guard(ex);
    term_t e = PL_new_term_ref();
    atom_t a = 0;
    if (PL_recorded(ex, e) && PL_get_atom(e, &a) && a == a_aborted) throw_aborted(goal, tl);
    throw_internal(std::string(what) + ": " + writeq_of(e));
  }
  return ok;
}

// '$aborted' reached us: from the watchdog (the goal intercepted the time-limit exception) or
// from abort/0 in KB code.
void EngineImpl::throw_aborted(std::string_view goal, double tl) {
  Watchdog::Slot* slot = current_slot();
  Diagnostic context = slot != nullptr ? contexts.copy(slot->current) : Diagnostic{};
  if (context.message.empty()) context.message = "in `" + std::string(goal) + "`";
  std::ostringstream msg;
  if (slot != nullptr && std::exchange(slot->aborted, false)) {
    msg << "time limit of " << tl << " s exceeded " << context.message
        << "; the goal intercepted the time-limit exception and was aborted";
    throw LimitExceeded(ErrorKind::time_limit,
                        one_diag(ErrorKind::time_limit, msg.str(), context.where));
  }
  msg << "abort/0 was called " << context.message;
  throw QueryError(ErrorKind::runtime, one_diag(ErrorKind::runtime, msg.str(), context.where));
}

atom_t EngineImpl::module_atom(std::string_view m) {
  if (m.empty()) throw std::invalid_argument("rmdp::kb: empty module name");
  const std::string key(m);
  {
    std::shared_lock lock(shared);
    auto it = module_atoms.find(key);
    if (it != module_atoms.end()) return it->second;
  }
  atom_t a = PL_new_atom_mbchars(REP_UTF8, m.size(), m.data());  // +1 reference
  std::unique_lock lock(shared);
  const auto [it, added] = module_atoms.emplace(key, a);
  if (!added) PL_unregister_atom(a);  // another thread was first
  return it->second;
}

double EngineImpl::time_limit_s(const QueryOptions& o) const {
  return static_cast<double>(o.time_limit.value_or(options.time_limit).count()) / 1000.0;
}

int64_t EngineImpl::stack_limit(const QueryOptions& o) const {
  return static_cast<int64_t>(o.stack_limit_bytes.value_or(options.stack_limit_bytes));
}

void EngineImpl::put_max(term_t t, const QueryOptions& o) const {
  if (o.max_solutions == std::numeric_limits<std::size_t>::max())
    PL_put_atom(t, a_inf);
  else
    check(PL_put_int64(t, static_cast<int64_t>(o.max_solutions)), "PL_put_int64");
}

void EngineImpl::put_limits(term_t tl, term_t sl, const QueryOptions& o) const {
  validate(o);
  check(PL_put_float(tl, time_limit_s(o)), "PL_put_float");
  check(PL_put_int64(sl, stack_limit(o)), "PL_put_int64");
}

term_t EngineImpl::expect_ok1(term_t result) {
  if (PL_is_functor(result, f_ok1)) return arg(result, 1);
  if (PL_is_functor(result, f_error5)) throw_query_error(result);
  throw_internal("unexpected runtime result " + writeq_of(result));
}

namespace {
// The arity of "name/arity", or -1 if `pi` is not of that form.
int indicator_arity(const std::string& pi, std::size_t slash) {
  if (slash == std::string::npos || slash == 0 || slash + 1 >= pi.size()) return -1;
  try {
    std::size_t used = 0;
    const int arity = std::stoi(pi.substr(slash + 1), &used);
    return used == pi.size() - slash - 1 ? arity : -1;
  } catch (const std::exception&) {
    return -1;
  }
}
}  // namespace

void EngineImpl::put_pi_list(term_t list, const std::vector<std::string>& pis) {
  term_t h = PL_new_term_ref();
  PL_put_nil(list);
  for (auto it = pis.rbegin(); it != pis.rend(); ++it) {
    const auto slash = it->rfind('/');
    const int arity = indicator_arity(*it, slash);
    if (arity < 0)
      throw Error(
          ErrorKind::usage,
          one_diag(ErrorKind::usage, "not a predicate indicator (name/arity): '" + *it + "'"));
    term_t n = PL_new_term_ref(), a = PL_new_term_ref();
    put_text(n, std::string_view(*it).substr(0, slash), PL_ATOM);
    check(PL_put_integer(a, arity), "PL_put_integer");
    check(PL_cons_functor(h, f_slash2, n, a), "PL_cons_functor");
    check(PL_cons_list(list, h, list), "PL_cons_list");
  }
}

SourceLocation EngineImpl::source_of(std::string_view module) {
  const atom_t m = module_atom(module);
  std::shared_lock lock(shared);
  auto it = module_sources.find(m);
  return it == module_sources.end() ? SourceLocation{} : SourceLocation{it->second.file, 0, 0};
}

// The calling thread's cache answers most calls without the shared lock.
Symbol EngineImpl::adopt(atom_t a) {
  PrologThread* t = current_thread();
  if (t != nullptr && t->adopted.contains(a)) return SymbolAccess::make(a);
  {
    std::unique_lock lock(shared);
    if (registered.insert(a).second) PL_register_atom(a);
  }
  if (t != nullptr) t->adopted.insert(a);
  return SymbolAccess::make(a);
}

Symbol EngineImpl::adopt_referenced(atom_t a) {
  {
    std::unique_lock lock(shared);
    if (!registered.insert(a).second) PL_unregister_atom(a);  // already held
  }
  if (PrologThread* t = current_thread()) t->adopted.insert(a);
  return SymbolAccess::make(a);
}

// References into `names` stay valid: an unordered_map never moves its elements.
const std::string& EngineImpl::name(Symbol s) {
  {
    std::shared_lock lock(shared);
    auto it = names.find(s.handle());
    if (it != names.end()) return it->second;
  }
  StringsMark mark;
  size_t len = 0;
  char* txt = nullptr;
  if (!PL_atom_mbchars(s.handle(), &len, &txt, REP_UTF8 | BUF_DISCARDABLE))
    throw std::invalid_argument("rmdp::kb: invalid symbol");
  std::unique_lock lock(shared);
  return names.emplace(s.handle(), std::string(txt, len)).first->second;
}

std::string EngineImpl::to_string(const GroundAtom& atom) {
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

}  // namespace rmdp::kb::detail
