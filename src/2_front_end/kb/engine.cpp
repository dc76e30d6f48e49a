// rmdp::kb::Engine: the process-wide instance, consulting, ad-hoc queries and symbols.
// Prepared and state queries are in prepared_query.cpp and state_query.cpp.
#include "rmdp/2_front_end/kb/engine.hpp"

#include <SWI-Prolog.h>

#include <mutex>

#include "conversion.hpp"
#include "diagnostics.hpp"
#include "engine_impl.hpp"
#include "nesting.hpp"
#include "prolog_guards.hpp"
#include "terms.hpp"

namespace rmdp::kb {
namespace {

std::mutex g_instance_mutex;
std::unique_ptr<Engine>& instance_holder() {
  static std::unique_ptr<Engine> holder;  // destroyed at exit -> PL_cleanup
  return holder;
}

// ConsultError (syntax) naming every source that nests brackets too deeply.
void check_consult_nesting(std::span<const Source> sources) {
  std::vector<Diagnostic> too_deep;
  for (const Source& src : sources)
    if (const auto at = detail::bracket_excess(src.text)) {
      SourceLocation where{std::string(src.name), src.first_line - 1 + at->line, at->column};
      auto d =
          detail::one_diag(ErrorKind::syntax, detail::nesting_message("text"), std::move(where));
      too_deep.push_back(std::move(d.front()));
    }
  if (!too_deep.empty()) throw ConsultError(ErrorKind::syntax, std::move(too_deep));
}

// `sources` as the list [src(Text, Name, FirstLine), ...] in `list`.
void put_sources(detail::EngineImpl& I, term_t list, std::span<const Source> sources) {
  PL_put_nil(list);
  term_t t = PL_new_term_ref(), f = PL_new_term_ref(), n = PL_new_term_ref(), s = PL_new_term_ref();
  for (auto it = sources.rbegin(); it != sources.rend(); ++it) {
    detail::put_text(t, it->text);
    detail::put_text(f, it->name);
    detail::check(PL_put_integer(n, it->first_line), "PL_put_integer");
    detail::check(PL_cons_functor(s, I.f_src3, t, f, n), "PL_cons_functor");
    detail::check(PL_cons_list(list, s, list), "PL_cons_list");
  }
}

std::vector<Diagnostic> diags_of(term_t list) {
  std::vector<Diagnostic> diags;
  detail::for_each_element(list, [&](term_t d) { diags.push_back(detail::diag_of(d)); });
  return diags;
}

}  // namespace

Engine& Engine::instance() {
  std::lock_guard lock(g_instance_mutex);
  auto& h = instance_holder();
  if (!h) {
    h.reset(new Engine(EngineOptions{}));
    detail::set_engine_alive(true);
  }
  return *h;
}

Engine& Engine::initialise(const EngineOptions& options) {
  std::lock_guard lock(g_instance_mutex);
  auto& h = instance_holder();
  if (h) throw std::logic_error("rmdp::kb::Engine::initialise: the engine already exists");
  h.reset(new Engine(options));
  detail::set_engine_alive(true);
  return *h;
}

bool Engine::prolog_initialised() noexcept {
  return PL_is_initialised(nullptr, nullptr) != 0;
}

Engine::Engine(const EngineOptions& options)
    : impl_(std::make_unique<detail::EngineImpl>(options)) {}

Engine::~Engine() {
  detail::set_engine_alive(false);
}

const EngineOptions& Engine::options() const noexcept {
  return impl_->options;
}

std::vector<Diagnostic> Engine::consult(std::string_view module, std::span<const Source> sources,
                                        const QueryOptions& opts) {
  detail::EngineImpl& I = *impl_;
  I.check_main("consult");
  check_consult_nesting(sources);
  if (!sources.empty()) {
    const atom_t m = I.module_atom(module);
    std::unique_lock lock(I.shared);
    I.module_sources.emplace(m, SourceLocation{std::string(sources.front().name), 0, 0});
  }
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(5);
  PL_put_atom(a, I.module_atom(module));
  put_sources(I, a + 1, sources);
  I.put_limits(a + 2, a + 3, opts);
  I.set_adhoc("while loading the knowledge base", I.source_of(module));
  if (!I.call(I.p_consult, a, "consult_sources/5", "directive", I.time_limit_s(opts)))
    detail::throw_internal("consult_sources/5 failed");
  std::vector<Diagnostic> diags = diags_of(detail::arg(a + 4, 1));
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

namespace {
// declare_dynamic(M, PIs, Kind, Result) of the runtime, Kind = dynamic or thread_local.
void declare(detail::EngineImpl& I, std::string_view module,
             const std::vector<std::string>& indicators, const char* kind) {
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(4);
  PL_put_atom(a, I.module_atom(module));
  I.put_pi_list(a + 1, indicators);
  detail::check(PL_put_atom_chars(a + 2, kind), "PL_put_atom_chars");
  if (!I.call(I.p_declare, a, "declare_dynamic/4"))
    detail::throw_internal("declare_dynamic/4 failed");
  if (PL_is_functor(a + 3, I.f_error1))
    throw Error(ErrorKind::usage, diags_of(detail::arg(a + 3, 1)));
}
}  // namespace

void Engine::declare_dynamic(std::string_view module, const std::vector<std::string>& indicators) {
  impl_->check_main("declare_dynamic");
  declare(*impl_, module, indicators, "dynamic");
}

void Engine::declare_thread_local(std::string_view module,
                                  const std::vector<std::string>& indicators) {
  impl_->check_main("declare_thread_local");
  declare(*impl_, module, indicators, "thread_local");
}

void Engine::unload(std::string_view module) {
  detail::EngineImpl& I = *impl_;
  I.check_main("unload");
  detail::ForeignFrame frame;
  term_t a = PL_new_term_ref();
  PL_put_atom(a, I.module_atom(module));
  I.call(I.p_unload, a, "unload_kb/1");
}

Solutions Engine::query_all(std::string_view module, std::string_view goal,
                            const QueryOptions& opts) {
  detail::EngineImpl& I = *impl_;
  I.check_thread();
  detail::check_query_nesting(goal);
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(6);
  PL_put_atom(a, I.module_atom(module));
  detail::put_text(a + 1, goal);
  I.put_max(a + 2, opts);
  I.put_limits(a + 3, a + 4, opts);
  I.set_adhoc("in `" + std::string(goal) + "`", I.source_of(module));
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

Symbol Engine::symbol(std::string_view name) {
  detail::EngineImpl& I = *impl_;
  I.check_thread();
  return I.adopt_referenced(PL_new_atom_mbchars(REP_UTF8, name.size(), name.data()));
}

const std::string& Engine::name(Symbol s) {
  impl_->check_thread();
  return impl_->name(s);
}

std::string Engine::to_string(const GroundAtom& atom) {
  impl_->check_thread();
  return impl_->to_string(atom);
}

}  // namespace rmdp::kb
