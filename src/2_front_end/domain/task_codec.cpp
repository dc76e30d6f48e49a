// Binary encoding of a Domain and its CompiledTask (see task_codec.hpp). Each type is written by
// one overload of put() and read back by the matching get(); a struct is its fields in order
// (fields() below, shared by both directions), a vector its count then its elements, an optional
// a flag then its value.

#include "rmdp/2_front_end/domain/task_codec.hpp"

#include <bit>
#include <concepts>
#include <cstdint>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::domain {
namespace {

static_assert(std::endian::native == std::endian::little ||
              std::endian::native == std::endian::big);
// A size is written as a u64, by the overload for std::uint64_t.
static_assert(std::is_same_v<std::size_t, std::uint64_t>);

class Writer {
 public:
  void u8(std::uint8_t x) { out_.push_back(static_cast<char>(x)); }
  void u32(std::uint32_t x) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void u64(std::uint64_t x) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void f64(double x) { u64(std::bit_cast<std::uint64_t>(x)); }
  void boolean(bool b) { u8(b ? 1 : 0); }
  void text(const std::string& s) {
    u64(s.size());
    out_ += s;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(in_[at_++]);
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t x = 0;
    for (int i = 0; i < 4; ++i)
      x |= std::uint32_t{static_cast<unsigned char>(in_[at_++])} << (8 * i);
    return x;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t x = 0;
    for (int i = 0; i < 8; ++i)
      x |= std::uint64_t{static_cast<unsigned char>(in_[at_++])} << (8 * i);
    return x;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  bool boolean() { return u8() != 0; }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  /// A count of elements of at least `bytes_each` bytes that the rest of the input can hold.
  std::size_t count(std::size_t bytes_each) {
    const std::size_t n = u64();
    if (bytes_each > 0 && n > (in_.size() - at_) / bytes_each) fail();
    return n;
  }
  void finish() const {
    if (at_ != in_.size()) fail();
  }
  [[noreturn]] static void fail() {
    throw Error("malformed compiled-task data (not produced by this build's encoder)");
  }

 private:
  void need(std::size_t n) const {
    if (in_.size() - at_ < n) fail();
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

// ---------------------------------------------------------------- structs as their fields

template <class S, class T>
concept Is = std::same_as<std::remove_const_t<S>, T>;

void fields(Is<SourceLocation> auto& l, auto&& f) {
  f(l.file, l.line, l.column);
}
void fields(Is<SourceText> auto& t, auto&& f) {
  f(t.text, t.start);
}
void fields(Is<TemplateTerm> auto& t, auto&& f) {
  f(t.is_variable, t.variable, t.constant);
}
void fields(Is<AtomTemplate> auto& a, auto&& f) {
  f(a.predicate, a.arguments, a.location);
}
void fields(Is<StaticPredicate> auto& s, auto&& f) {
  f(s.name, s.argument_types, s.location);
}
void fields(Is<StaticFact> auto& s, auto&& f) {
  f(s.predicate, s.arguments, s.location);
}
void fields(Is<Constraint> auto& c, auto&& f) {
  f(c.name, c.goal, c.location);
}
void fields(Is<EffectVariable> auto& v, auto&& f) {
  f(v.name, v.type, v.location);
}
void fields(Is<EffectBranch> auto& b, auto&& f) {
  f(b.probability, b.effects, b.location);
}
void fields(Is<EffectSchema> auto& e, auto&& f) {
  f(e.kind, e.atoms, e.reward, e.condition, e.variables, e.effects, e.branches, e.location);
}
void fields(Is<OutcomeSchema> auto& o, auto&& f) {
  f(o.probability, o.add, o.del, o.location, o.effects);
}
void fields(Is<ActionSchema> auto& a, auto&& f) {
  f(a.predicate, a.parameters, a.precondition, a.outcomes, a.outcome_generator, a.location,
    a.guarded);
}
void fields(Is<StateReward> auto& s, auto&& f) {
  f(s.value, s.condition, s.location);
}
void fields(Is<ActionReward> auto& a, auto&& f) {
  f(a.value, a.action, a.arguments, a.condition, a.location);
}
void fields(Is<InitialDistribution> auto& i, auto&& f) {
  f(i.uniform, i.templates, i.where, i.states, i.location);
}
void fields(Is<Parameter> auto& p, auto&& f) {
  f(p.name, p.type, p.default_value, p.location, p.kind, p.value);
}
// All but the vocabulary, which is written first and shared.
void fields(Is<Domain> auto& d, auto&& f) {
  f(d.name, d.location, d.role, d.observed, d.declared_at, d.statics, d.facts, d.knowledge_base,
    d.constraints, d.actions, d.state_rewards, d.action_rewards, d.goal, d.terminals, d.initial,
    d.discount, d.horizon, d.parameters);
}
// All but the Herbrand bases, which are made from the shared vocabulary.
void fields(Is<model::TabularRmdpData> auto& m, auto&& f) {
  f(m.state_descriptions, m.action_descriptions, m.pair_offset, m.pair_action, m.outcome_offset,
    m.outcome_state, m.outcome_probability, m.outcome_reward, m.state_reward, m.goal, m.terminal,
    m.initial, m.discount, m.horizon);
}
void fields(Is<CompileStatistics> auto& s, auto&& f) {
  f(s.states, s.ground_actions, s.pairs, s.transitions, s.constraint_checks, s.seconds);
}

// ---------------------------------------------------------------------------------- put

void put(Writer& w, bool b) {
  w.boolean(b);
}
void put(Writer& w, std::uint32_t x) {
  w.u32(x);
}
void put(Writer& w, std::uint64_t x) {
  w.u64(x);
}
void put(Writer& w, double x) {
  w.f64(x);
}
void put(Writer& w, const std::string& s) {
  w.text(s);
}
void put(Writer& w, StateRole role) {
  w.boolean(role == StateRole::derived);
}
void put(Writer& w, EffectSchema::Kind kind) {
  w.u8(static_cast<std::uint8_t>(kind));
}
void put(Writer& w, Parameter::Kind kind) {
  w.u8(static_cast<std::uint8_t>(kind));
}
void put(Writer& w, const model::StateDescription& s) {
  w.u64(s.size());
  for (const AtomId a : s.atoms()) w.u32(a);
}
template <class T>
void put(Writer& w, const std::optional<T>& x) {
  w.boolean(x.has_value());
  if (x) put(w, *x);
}
template <class A, class B>
void put(Writer& w, const std::pair<A, B>& p) {
  put(w, p.first);
  put(w, p.second);
}
template <class T>
void put(Writer& w, const std::vector<T>& v) {
  w.u64(v.size());
  for (const T& x : v) put(w, x);
}
template <class T>
void put(Writer& w, const T& x) {
  fields(x, [&](const auto&... field) { (put(w, field), ...); });
}
template <class... T>
requires(sizeof...(T) > 1) void put(Writer& w, const T&... x) {
  (put(w, x), ...);
}

// ---------------------------------------------------------------------------------- get

// The fewest bytes that encode a T: what a count of Ts is checked against before allocating.
template <class T>
std::size_t min_bytes() {
  if constexpr (std::is_same_v<T, bool> || std::is_enum_v<T>)
    return 1;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return 4;
  else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string> ||
                     std::is_same_v<T, model::StateDescription>)
    return 8;  // a u64, a double, or the count of a string or description
  else if constexpr (requires { typename T::value_type; })
    return std::is_same_v<T, std::optional<typename T::value_type>> ? 1 : 8;
  else if constexpr (requires { typename T::first_type; })
    return min_bytes<typename T::first_type>() + min_bytes<typename T::second_type>();
  else {
    static const std::size_t n = [] {
      T x{};
      std::size_t sum = 0;
      fields(x,
             [&](auto&... field) { ((sum += min_bytes<std::decay_t<decltype(field)>>()), ...); });
      return sum;
    }();
    return n;
  }
}

void get(Reader& r, bool& b) {
  b = r.boolean();
}
void get(Reader& r, std::uint32_t& x) {
  x = r.u32();
}
void get(Reader& r, std::uint64_t& x) {
  x = r.u64();
}
void get(Reader& r, double& x) {
  x = r.f64();
}
void get(Reader& r, std::string& s) {
  s = r.text();
}
void get(Reader& r, StateRole& role) {
  role = r.boolean() ? StateRole::derived : StateRole::fluent;
}
void get(Reader& r, EffectSchema::Kind& kind) {
  const std::uint8_t x = r.u8();
  if (x > static_cast<std::uint8_t>(EffectSchema::Kind::probabilistic)) r.fail();
  kind = static_cast<EffectSchema::Kind>(x);
}
void get(Reader& r, Parameter::Kind& kind) {
  const std::uint8_t x = r.u8();
  if (x > static_cast<std::uint8_t>(Parameter::Kind::count)) r.fail();
  kind = static_cast<Parameter::Kind>(x);
}
void get(Reader& r, model::StateDescription& s) {
  std::vector<AtomId> atoms(r.count(4));
  for (auto& a : atoms) a = r.u32();
  s = model::StateDescription(atoms);
}
void get(Reader& r, std::vector<bool>& v) {
  v.resize(r.count(1));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = r.boolean();
}
template <class T>
void get(Reader& r, std::optional<T>& x) {
  x.reset();
  if (r.boolean()) get(r, x.emplace());
}
template <class A, class B>
void get(Reader& r, std::pair<A, B>& p) {
  get(r, p.first);
  get(r, p.second);
}
template <class T>
void get(Reader& r, std::vector<T>& v) {
  v.resize(r.count(min_bytes<T>()));
  for (T& x : v) get(r, x);
}
template <class T>
void get(Reader& r, T& x) {
  fields(x, [&](auto&... field) { (get(r, field), ...); });
}
template <class... T>
requires(sizeof...(T) > 1) void get(Reader& r, T&... x) {
  (get(r, x), ...);
}

// ----------------------------------------------------------------------------- vocabulary

void put(Writer& w, const model::Vocabulary& v) {
  w.u64(v.num_types());
  for (TypeId t = 0; t < v.num_types(); ++t) put(w, v.type(t).name, v.type(t).supertypes);
  w.u64(v.num_constants());
  for (ConstantId c = 0; c < v.num_constants(); ++c) put(w, v.constant(c).name, v.constant(c).type);
  w.u64(v.num_predicates());
  for (PredicateId p = 0; p < v.num_predicates(); ++p) {
    const model::Predicate& pred = v.predicate(p);
    put(w, pred.name, pred.kind == model::PredicateKind::action, pred.argument_types);
  }
}

// Ids are dense and given in order, so adding in id order gives every name its original id. A
// supertype may have a larger id than its subtype (Vocabulary::add_supertype), so the edges are
// added once every type exists, each type's in its original order.
std::shared_ptr<model::Vocabulary> get_vocabulary(Reader& r) {
  auto v = std::make_shared<model::Vocabulary>();
  const std::size_t types = r.count(9);
  std::vector<std::vector<TypeId>> supertypes(types);
  for (std::size_t i = 0; i < types; ++i) {
    std::string name;
    get(r, name, supertypes[i]);
    v->add_type(std::move(name));
  }
  for (std::size_t i = 0; i < types; ++i)
    for (TypeId s : supertypes[i]) v->add_supertype(static_cast<TypeId>(i), s);
  const std::size_t constants = r.count(12);
  for (std::size_t i = 0; i < constants; ++i) {
    std::string name;
    TypeId type = 0;
    get(r, name, type);
    v->add_constant(std::move(name), type);
  }
  const std::size_t predicates = r.count(17);
  for (std::size_t i = 0; i < predicates; ++i) {
    std::string name;
    bool action = false;
    std::vector<TypeId> argument_types;
    get(r, name, action, argument_types);
    v->add_predicate(std::move(name),
                     action ? model::PredicateKind::action : model::PredicateKind::state,
                     std::move(argument_types));
  }
  return v;
}

}  // namespace

std::string encode(const Domain& domain, const CompiledTask& task) {
  Writer w;
  put(w, *domain.vocabulary);
  put(w, domain);
  put(w, task.domain_name, task.parameters, task.model.data(), task.observed, task.statistics);
  return w.take();
}

DomainTask decode(std::string_view bytes) {
  Reader r(bytes);
  std::shared_ptr<model::Vocabulary> vocabulary = get_vocabulary(r);
  Domain domain;
  domain.vocabulary = vocabulary;
  get(r, domain);
  std::string name;
  std::vector<std::pair<std::string, std::string>> parameters;
  model::TabularRmdpData m;
  m.state_atoms = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::state);
  m.action_atoms = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::action);
  std::vector<bool> observed;
  CompileStatistics statistics;
  get(r, name, parameters, m, observed, statistics);
  CompiledTask task{{std::move(name), std::move(parameters), model::TabularRmdp(std::move(m)),
                     std::move(observed)},
                    statistics};
  r.finish();
  return DomainTask{std::move(domain), std::move(task)};
}

}  // namespace rmdp::domain
