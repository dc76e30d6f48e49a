// rmdp::kb prepared queries: Engine::prepare and PreparedQuery.  See prepared_query.hpp.
#include "rmdp/2_front_end/kb/prepared_query.hpp"

#include <SWI-Prolog.h>

#include <stdexcept>
#include <thread>
#include <utility>

#include "conversion.hpp"
#include "diagnostics.hpp"
#include "engine_impl.hpp"
#include "nesting.hpp"
#include "prolog_guards.hpp"
#include "terms.hpp"

namespace rmdp::kb {
namespace detail {

struct PreparedQueryState {
  EngineImpl* engine = nullptr;
  std::uint64_t thread = 0;   // the PrologThread::serial of the thread that made it
  atom_t module = 0;          // registered
  record_t record = nullptr;  // q(Goal, OutVars, ParamVars, OutNames)
  std::vector<std::string> variables;
  std::size_t n_parameters = 0;
  std::string text;
  std::size_t context = 0;  // its description for the watchdog

  PreparedQueryState() = default;
  PreparedQueryState(const PreparedQueryState&) = delete;
  PreparedQueryState& operator=(const PreparedQueryState&) = delete;
  ~PreparedQueryState() {
    if (record != nullptr && engine_alive() && current_thread() != nullptr) PL_erase(record);
  }
};

}  // namespace detail

PreparedQuery Engine::prepare(std::string_view module, std::string_view goal,
                              std::vector<std::string> parameters) {
  detail::EngineImpl& I = *impl_;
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
  I.set_adhoc("in `" + std::string(goal) + "`", I.source_of(module));
  if (!I.call(I.p_prepare, a, "prepare_query/6", goal, I.time_limit_s(defaults)))
    detail::throw_internal("prepare_query/6 failed");
  term_t q = I.expect_ok1(a + 5);  // q(Goal, OutVars, ParamVars, OutNames)
  auto state = std::make_unique<detail::PreparedQueryState>();
  detail::for_each_element(detail::arg(q, 4),
                           [&](term_t n) { state->variables.push_back(detail::text_of(n)); });
  state->engine = &I;
  state->thread = I.check_thread().serial;
  state->module = I.module_atom(module);
  state->record = PL_record(q);
  state->n_parameters = parameters.size();
  state->text = std::string(goal);
  state->context = I.contexts.add("in `" + std::string(goal) + "`", I.source_of(module));
  return PreparedQuery(std::move(state));
}

PreparedQuery::PreparedQuery(std::unique_ptr<detail::PreparedQueryState> state)
    : state_(std::move(state)) {}
PreparedQuery::PreparedQuery(PreparedQuery&&) noexcept = default;
PreparedQuery& PreparedQuery::operator=(PreparedQuery&&) noexcept = default;
PreparedQuery::~PreparedQuery() = default;

const std::vector<std::string>& PreparedQuery::variables() const noexcept {
  static const std::vector<std::string> none;
  return state_ ? state_->variables : none;
}

Solutions PreparedQuery::all(std::span<const Value> arguments, const QueryOptions& opts) {
  if (!state_) throw std::logic_error("rmdp::kb::PreparedQuery: moved-from object");
  const detail::PreparedQueryState& S = *state_;
  detail::EngineImpl& I = *S.engine;
  I.check_bound(S.thread, "PreparedQuery");
  if (arguments.size() != S.n_parameters)
    throw std::invalid_argument("rmdp::kb::PreparedQuery: expected " +
                                std::to_string(S.n_parameters) + " arguments, got " +
                                std::to_string(arguments.size()));
  detail::ForeignFrame frame;
  term_t q = PL_new_term_ref();
  detail::check(PL_recorded(S.record, q), "PL_recorded");
  term_t a = PL_new_term_refs(8);
  PL_put_atom(a, S.module);
  detail::put_text(a + 1, S.text);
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
  I.set_context(S.context);
  if (!I.call(I.p_run_goal, a, "run_goal/8", S.text, I.time_limit_s(opts)))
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

}  // namespace rmdp::kb
