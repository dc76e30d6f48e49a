// rmdp::kb state queries: Engine::state_query and StateQuery.  See state_query.hpp.
#include "rmdp/2_front_end/kb/state_query.hpp"

#include <SWI-Prolog.h>

#include <algorithm>
#include <array>
#include <exception>
#include <stdexcept>
#include <thread>
#include <utility>

#include "conversion.hpp"
#include "diagnostics.hpp"
#include "engine_impl.hpp"
#include "prolog_guards.hpp"
#include "terms.hpp"

namespace rmdp::kb {
namespace detail {

struct StateQueryState {
  struct Fluent {
    atom_t name;
    std::size_t arity;
    functor_t functor;
  };
  EngineImpl* engine = nullptr;
  std::uint64_t thread = 0;   // the PrologThread::serial of the thread that made it
  atom_t module = 0;          // registered
  record_t record = nullptr;  // s(FluentHeads, DerivedGoals)
  std::int64_t key = 0;       // of its dispatcher over the derived goals (prepare_state_goals/3)
  std::vector<Fluent> fluents;
  std::size_t context = 0;  // its description for the watchdog

  StateQueryState() = default;
  StateQueryState(const StateQueryState&) = delete;
  StateQueryState& operator=(const StateQueryState&) = delete;
  ~StateQueryState() {
    if (record != nullptr && engine_alive() && current_thread() != nullptr) PL_erase(record);
  }

  // The declared fluent of `atom`; std::invalid_argument if there is none.
  const Fluent& fluent_of(const GroundAtom& atom) const { return fluents[fluent_index(atom)]; }
  std::size_t fluent_index(const GroundAtom& atom) const {
    std::size_t found = fluents.size();  // few fluents: linear search beats hashing
    for (std::size_t i = 0; i < fluents.size(); ++i)
      if (fluents[i].name == atom.predicate.handle() && fluents[i].arity == atom.args.size())
        found = i;
    if (found == fluents.size())
      throw std::invalid_argument("rmdp::kb::StateQuery: " + engine->to_string(atom) +
                                  " is not an atom of a declared fluent");
    return found;
  }
};

namespace {

// One fact of `atom` (of fluent `fl`) in `fact`, its arguments built in `av`.
void put_fact(const StateQueryState::Fluent& fl, const GroundAtom& atom, term_t av, term_t fact) {
  for (std::size_t i = 0; i < atom.args.size(); ++i) {
    const Constant& c = atom.args[i];
    if (c.is_symbol())
      PL_put_atom(av + i, c.symbol().handle());
    else
      check(PL_put_int64(av + i, c.as_integer()), "PL_put_int64");
  }
  if (fl.arity == 0)
    PL_put_atom(fact, fl.name);
  else
    check(PL_cons_functor_v(fact, fl.functor, av), "PL_cons_functor_v");
}

// `state` as a list of facts in `list`, built back to front with one scratch argument block.
void put_facts(const StateQueryState& S, term_t list, std::span<const GroundAtom> state) {
  std::size_t max_arity = 0;
  for (const auto& f : state) max_arity = std::max(max_arity, f.args.size());
  term_t av = PL_new_term_refs(static_cast<int>(std::max<std::size_t>(max_arity, 1)));
  term_t fact = PL_new_term_ref();
  PL_put_nil(list);
  for (auto it = state.rbegin(); it != state.rend(); ++it) {
    put_fact(S.fluent_of(*it), *it, av, fact);
    check(PL_cons_list(list, fact, list), "PL_cons_list");
  }
}

// `state` as eval_states/8 takes it in `list`: one list of facts per declared fluent, in the order
// of the declaration, each in the order of `state`. `groups` holds one term per fluent.
void put_fact_groups(const StateQueryState& S, term_t list, std::span<const GroundAtom> state,
                     term_t groups, term_t av, term_t fact) {
  for (std::size_t f = 0; f < S.fluents.size(); ++f) PL_put_nil(groups + f);
  for (auto it = state.rbegin(); it != state.rend(); ++it) {
    const std::size_t f = S.fluent_index(*it);
    put_fact(S.fluents[f], *it, av, fact);
    check(PL_cons_list(groups + f, fact, groups + f), "PL_cons_list");
  }
  PL_put_nil(list);
  for (std::size_t f = S.fluents.size(); f-- > 0;)
    check(PL_cons_list(list, groups + f, list), "PL_cons_list");
}

[[noreturn]] void throw_derived_error(const char* what, term_t t) {
  throw QueryError(ErrorKind::runtime,
                   one_diag(ErrorKind::runtime, std::string(what) + writeq_of(t)));
}

// A derived result `t` as a flat ground atom; `x` is a scratch reference.
GroundAtom ground_atom_of(EngineImpl& I, term_t t, term_t x) {
  atom_t name = 0;
  size_t arity = 0;
  if (!PL_get_name_arity(t, &name, &arity))
    throw_derived_error("derived result is not an atom: ", t);
  GroundAtom g{I.adopt(name), {}};
  g.args.reserve(arity);
  for (size_t i = 1; i <= arity; ++i) {
    check(PL_get_arg(i, t, x), "PL_get_arg");
    atom_t av_atom = 0;
    int64_t iv = 0;
    if (PL_get_atom(x, &av_atom))
      g.args.emplace_back(I.adopt(av_atom));
    else if (PL_is_integer(x) && PL_get_int64(x, &iv))
      g.args.push_back(Constant::integer(iv));
    else
      throw_derived_error("derived atom is not flat and ground: ", t);
  }
  return g;
}

// The atoms a batch's answers name, adopted once per batch: the answers of a batch repeat a few
// predicate names and constants, and EngineImpl::adopt is a hash look-up per call.
class AdoptedAtoms {
 public:
  explicit AdoptedAtoms(EngineImpl& engine) : engine_(engine) {}
  Symbol operator()(atom_t a) {
    for (std::size_t i = 0; i < size_; ++i)
      if (atoms_[i] == a) return SymbolAccess::make(a);
    const Symbol s = engine_.adopt(a);
    atoms_[next_] = a;
    next_ = (next_ + 1) % atoms_.size();
    size_ = std::max(size_, next_ == 0 ? atoms_.size() : next_);
    return s;
  }

 private:
  EngineImpl& engine_;
  std::array<atom_t, 16> atoms_{};
  std::size_t size_ = 0, next_ = 0;
};

// `t` into `g` if it is a flat ground atom (as ground_atom_of gives it, reusing g's storage),
// else false with `g` unspecified; `x` is a scratch reference.
bool put_flat_ground(AdoptedAtoms& adopt, term_t t, term_t x, GroundAtom& g) {
  atom_t name = 0;
  size_t arity = 0;
  if (!PL_get_name_arity(t, &name, &arity)) return false;
  g.args.clear();
  for (size_t i = 1; i <= arity; ++i) {
    check(PL_get_arg(i, t, x), "PL_get_arg");
    atom_t av_atom = 0;
    int64_t iv = 0;
    if (PL_get_atom(x, &av_atom))
      g.args.emplace_back(adopt(av_atom));
    else if (!PL_is_integer(x))
      return false;
    else if (PL_get_int64(x, &iv))
      g.args.push_back(Constant::integer(iv));
    else
      throw_derived_error("derived atom is not flat and ground: ", t);
  }
  g.predicate = adopt(name);
  return true;
}

// The I-Answer pairs of eval_states/8 into `out` (one element per state): sorted by I, each
// state's answers are a run, in their order. A derived atom that cannot be read (an integer
// argument beyond 64 bits) is the error of its state: `out` keeps the states before it, and the
// state's index is returned with `error`; else out.size().
std::size_t read_answers(EngineImpl& I, term_t pairs, std::vector<StateAnswers>& out,
                         std::exception_ptr& error) {
  term_t t = PL_new_term_ref();
  term_t x = PL_new_term_ref();
  std::vector<std::size_t> used(out.size(), 0);  // atoms of out[i] filled so far
  AdoptedAtoms adopt(I);
  std::size_t i = 0;
  try {
    for_each_element(pairs, [&](term_t pair) {
      std::int64_t state = 0;
      check(PL_get_arg(1, pair, x) && PL_get_int64(x, &state), "state index");
      check(PL_get_arg(2, pair, t), "PL_get_arg");
      i = static_cast<std::size_t>(state);
      StateAnswers& into = out[i];
      if (used[i] == into.atoms.size()) into.atoms.emplace_back();
      if (put_flat_ground(adopt, t, x, into.atoms[used[i]]))
        ++used[i];
      else
        into.terms.push_back(value_of(t, 0));
    });
  } catch (const QueryError&) {
    error = std::current_exception();
    out.resize(i);
  }
  for (std::size_t k = 0; k < out.size(); ++k) out[k].atoms.resize(used[k]);
  return error ? i : out.size();
}

// Workers that assert states into the same shared fluents would see each other's facts: inside
// parallel() on several threads, a state query needs thread-local fluents.  `module` is the
// module's atom, `heads` the fluents' heads.
void check_thread_local(EngineImpl& I, term_t module, term_t heads) {
  term_t a = PL_new_term_refs(3);
  check(PL_put_term(a, module), "PL_put_term");
  check(PL_put_term(a + 1, heads), "PL_put_term");
  if (!I.call(I.p_shared_fluents, a, "shared_fluents/3")) throw_internal("shared_fluents/3 failed");
  std::string shared;
  for_each_element(a + 2,
                   [&](term_t pi) { shared += (shared.empty() ? "" : ", ") + writeq_of(pi); });
  if (!shared.empty())
    throw Error(ErrorKind::usage,
                one_diag(ErrorKind::usage,
                         "fluents " + shared +
                             " are shared by every thread: declare them with "
                             "Engine::declare_thread_local to evaluate states in parallel"));
}

// The query's state, once it is known to be usable on this thread.
const StateQueryState& usable(const std::unique_ptr<StateQueryState>& state) {
  if (!state) throw std::logic_error("rmdp::kb::StateQuery: moved-from object");
  state->engine->check_bound(state->thread, "StateQuery");
  return *state;
}

// The fluents' heads and the derived goals recorded by Engine::state_query, into heads and goals.
void put_heads_and_goals(const StateQueryState& S, term_t heads, term_t goals) {
  term_t s = PL_new_term_ref();
  check(PL_recorded(S.record, s), "PL_recorded");
  check(PL_get_arg(1, s, heads), "PL_get_arg");
  check(PL_get_arg(2, s, goals), "PL_get_arg");
}

}  // namespace
}  // namespace detail

StateQuery Engine::state_query(std::string_view module, const std::vector<std::string>& fluents,
                               const std::vector<std::string>& derived) {
  detail::EngineImpl& I = *impl_;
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
  if (I.parallel_threads.load() > 1) detail::check_thread_local(I, a, detail::arg(a + 3, 1));
  auto state = std::make_unique<detail::StateQueryState>();
  detail::for_each_element(detail::arg(a + 3, 1), [&](term_t h) {
    atom_t n = 0;
    size_t ar = 0;
    detail::check(PL_get_name_arity(h, &n, &ar), "PL_get_name_arity");
    I.adopt(n);
    state->fluents.push_back(detail::StateQueryState::Fluent{n, ar, PL_new_functor(n, ar)});
  });
  term_t s = PL_new_term_ref();
  detail::check(PL_cons_functor(s, PL_new_functor(PL_new_atom("s"), 2), detail::arg(a + 3, 1),
                                detail::arg(a + 3, 2)),
                "PL_cons_functor");
  state->engine = &I;
  state->thread = I.check_thread().serial;
  state->module = I.module_atom(module);
  state->record = PL_record(s);
  term_t k = PL_new_term_refs(3);
  PL_put_atom(k, state->module);
  detail::check(PL_put_term(k + 1, detail::arg(a + 3, 2)), "PL_put_term");
  if (!I.call(I.p_prepare_state_goals, k, "prepare_state_goals/3"))
    detail::throw_internal("prepare_state_goals/3 failed");
  detail::check(PL_get_int64(k + 2, &state->key), "PL_get_int64");
  state->context = I.contexts.add("while evaluating a state", I.source_of(module));
  return StateQuery(std::move(state));
}

StateQuery::StateQuery(std::unique_ptr<detail::StateQueryState> state) : state_(std::move(state)) {}
StateQuery::StateQuery(StateQuery&&) noexcept = default;
StateQuery& StateQuery::operator=(StateQuery&&) noexcept = default;
StateQuery::~StateQuery() = default;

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
  const detail::StateQueryState& S = detail::usable(state_);
  detail::EngineImpl& I = *S.engine;
  out.clear();
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(7);
  PL_put_atom(a, S.module);
  detail::put_facts(S, a + 1, state);
  detail::put_heads_and_goals(S, a + 2, a + 3);
  I.put_limits(a + 4, a + 5, opts);
  I.set_context(S.context);
  if (!I.call(I.p_eval_state, a, "eval_state/7", "state query", I.time_limit_s(opts)))
    detail::throw_internal("eval_state/7 failed");
  term_t atoms = I.expect_ok1(a + 6);
  term_t x = PL_new_term_ref();
  detail::for_each_element(atoms, [&](term_t t) {
    if (terms && !detail::is_flat_ground(t))
      terms->push_back(detail::value_of(t, 0));
    else
      out.push_back(detail::ground_atom_of(I, t, x));
  });
}

void StateQuery::evaluate(std::span<const GroundAtom> atoms, std::span<const std::size_t> ends,
                          std::vector<StateAnswers>& out, const QueryOptions& opts) {
  std::exception_ptr error;
  const std::size_t failed = evaluate_batch(atoms, ends, out, opts, error);
  if (!error) return;
  // The answers of the states before the one that failed were lost with the error: evaluate them
  // again (should one of them fail now, under a time limit, its error is the first).
  if (failed > 0) evaluate(atoms, ends.first(failed), out, opts);
  std::rethrow_exception(error);
}

std::size_t StateQuery::evaluate_batch(std::span<const GroundAtom> atoms,
                                       std::span<const std::size_t> ends,
                                       std::vector<StateAnswers>& out, const QueryOptions& opts,
                                       std::exception_ptr& error) {
  const detail::StateQueryState& S = detail::usable(state_);
  detail::EngineImpl& I = *S.engine;
  // The atoms of `out` are kept until overwritten, so that their argument vectors are reused.
  out.resize(ends.size());
  for (StateAnswers& a : out) a.terms.clear();
  if (ends.empty()) return 0;
  detail::ForeignFrame frame;
  term_t a = PL_new_term_refs(8);
  PL_put_atom(a, S.module);
  detail::check(PL_put_int64(a + 1, S.key), "PL_put_int64");
  {
    std::size_t max_arity = 0;
    for (const GroundAtom& g : atoms) max_arity = std::max(max_arity, g.args.size());
    term_t av = PL_new_term_refs(static_cast<int>(std::max<std::size_t>(max_arity, 1)));
    term_t fact = PL_new_term_ref();
    term_t groups = PL_new_term_refs(static_cast<int>(std::max<std::size_t>(S.fluents.size(), 1)));
    term_t state = PL_new_term_ref();
    PL_put_nil(a + 2);
    for (std::size_t i = ends.size(); i-- > 0;) {
      const std::size_t begin = i == 0 ? 0 : ends[i - 1];
      detail::put_fact_groups(S, state, atoms.subspan(begin, ends[i] - begin), groups, av, fact);
      detail::check(PL_cons_list(a + 2, state, a + 2), "PL_cons_list");
    }
  }
  detail::put_heads_and_goals(S, a + 3, a + 4);
  I.put_limits(a + 5, a + 6, opts);
  I.set_context(S.context);
  if (!I.call(I.p_eval_states, a, "eval_states/8", "state query", I.time_limit_s(opts)))
    detail::throw_internal("eval_states/8 failed");
  if (PL_is_functor(a + 7, I.f_error6)) {
    std::int64_t failed = 0;
    detail::check(PL_get_int64(detail::arg(a + 7, 6), &failed), "PL_get_int64");
    out.resize(static_cast<std::size_t>(failed));
    for (StateAnswers& answers : out) answers.atoms.clear();
    try {
      detail::throw_query_error(a + 7);
    } catch (...) {
      error = std::current_exception();
    }
    return static_cast<std::size_t>(failed);
  }
  return detail::read_answers(I, I.expect_ok1(a + 7), out, error);
}

}  // namespace rmdp::kb
