// Binary encoding of a Domain and its CompiledTask (see task_codec.hpp).

#include "rmdp/2_front_end/domain/task_codec.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/1_model/model/herbrand_base.hpp"
#include "rmdp/1_model/model/tabular_rmdp.hpp"

namespace rmdp::domain {
namespace {

static_assert(std::endian::native == std::endian::little ||
              std::endian::native == std::endian::big);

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
  std::size_t size() { return static_cast<std::size_t>(u64()); }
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
    const std::size_t n = size();
    if (bytes_each > 0 && n > (in_.size() - at_) / bytes_each) fail();
    return n;
  }
  void finish() const {
    if (at_ != in_.size()) fail();
  }

 private:
  void need(std::size_t n) const {
    if (in_.size() - at_ < n) fail();
  }
  [[noreturn]] static void fail() {
    throw Error("malformed compiled-task data (not produced by this build's encoder)");
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

// ------------------------------------------------------------------ pieces

void put(Writer& w, const SourceLocation& l) {
  w.text(l.file);
  w.u64(l.line);
  w.u64(l.column);
}
SourceLocation get_location(Reader& r) {
  SourceLocation l;
  l.file = r.text();
  l.line = r.size();
  l.column = r.size();
  return l;
}

void put(Writer& w, const SourceText& t) {
  w.text(t.text);
  put(w, t.start);
}
SourceText get_text(Reader& r) {
  SourceText t;
  t.text = r.text();
  t.start = get_location(r);
  return t;
}

void put(Writer& w, const std::optional<SourceText>& t) {
  w.boolean(t.has_value());
  if (t) put(w, *t);
}
std::optional<SourceText> get_optional_text(Reader& r) {
  if (!r.boolean()) return std::nullopt;
  return get_text(r);
}

void put(Writer& w, const std::vector<bool>& v) {
  w.u64(v.size());
  for (const bool b : v) w.boolean(b);
}
std::vector<bool> get_bools(Reader& r) {
  std::vector<bool> v(r.count(1));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = r.boolean();
  return v;
}

void put(Writer& w, const std::vector<std::uint32_t>& v) {
  w.u64(v.size());
  for (const std::uint32_t x : v) w.u32(x);
}
std::vector<std::uint32_t> get_u32s(Reader& r) {
  std::vector<std::uint32_t> v(r.count(4));
  for (auto& x : v) x = r.u32();
  return v;
}

void put(Writer& w, const std::vector<std::size_t>& v) {
  w.u64(v.size());
  for (const std::size_t x : v) w.u64(x);
}
std::vector<std::size_t> get_sizes(Reader& r) {
  std::vector<std::size_t> v(r.count(8));
  for (auto& x : v) x = r.size();
  return v;
}

void put(Writer& w, const std::vector<double>& v) {
  w.u64(v.size());
  for (const double x : v) w.f64(x);
}
std::vector<double> get_doubles(Reader& r) {
  std::vector<double> v(r.count(8));
  for (auto& x : v) x = r.f64();
  return v;
}

template <class T, class F>
void put_all(Writer& w, const std::vector<T>& v, F each) {
  w.u64(v.size());
  for (const T& x : v) each(x);
}
template <class T, class F>
std::vector<T> get_all(Reader& r, std::size_t min_bytes, F each) {
  const std::size_t n = r.count(min_bytes);
  std::vector<T> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) v.push_back(each());
  return v;
}

void put(Writer& w, const std::vector<SourceLocation>& v) {
  put_all(w, v, [&](const SourceLocation& l) { put(w, l); });
}
std::vector<SourceLocation> get_locations(Reader& r) {
  return get_all<SourceLocation>(r, 24, [&] { return get_location(r); });
}

// ------------------------------------------------------------- vocabulary

void put(Writer& w, const model::Vocabulary& v) {
  w.u64(v.num_types());
  for (TypeId t = 0; t < v.num_types(); ++t) {
    w.text(v.type(t).name);
    w.boolean(v.type(t).supertype.has_value());
    if (v.type(t).supertype) w.u32(*v.type(t).supertype);
  }
  w.u64(v.num_constants());
  for (ConstantId c = 0; c < v.num_constants(); ++c) {
    w.text(v.constant(c).name);
    w.u32(v.constant(c).type);
  }
  w.u64(v.num_predicates());
  for (PredicateId p = 0; p < v.num_predicates(); ++p) {
    const model::Predicate& pred = v.predicate(p);
    w.text(pred.name);
    w.boolean(pred.kind == model::PredicateKind::action);
    put(w, pred.argument_types);
  }
}

// Ids are dense and given in order, so adding in id order gives every name its original id.
std::shared_ptr<model::Vocabulary> get_vocabulary(Reader& r) {
  auto v = std::make_shared<model::Vocabulary>();
  const std::size_t types = r.count(9);
  for (std::size_t i = 0; i < types; ++i) {
    std::string name = r.text();
    std::optional<TypeId> super;
    if (r.boolean()) super = r.u32();
    v->add_type(std::move(name), super);
  }
  const std::size_t constants = r.count(12);
  for (std::size_t i = 0; i < constants; ++i) {
    std::string name = r.text();
    v->add_constant(std::move(name), r.u32());
  }
  const std::size_t predicates = r.count(17);
  for (std::size_t i = 0; i < predicates; ++i) {
    std::string name = r.text();
    const auto kind = r.boolean() ? model::PredicateKind::action : model::PredicateKind::state;
    v->add_predicate(std::move(name), kind, get_u32s(r));
  }
  return v;
}

// ----------------------------------------------------------------- domain

void put(Writer& w, const AtomTemplate& a) {
  w.u32(a.predicate);
  put_all(w, a.arguments, [&](const TemplateTerm& t) {
    w.boolean(t.is_variable);
    w.text(t.variable);
    w.u32(t.constant);
  });
  put(w, a.location);
}
AtomTemplate get_template(Reader& r) {
  AtomTemplate a;
  a.predicate = r.u32();
  a.arguments = get_all<TemplateTerm>(r, 13, [&] {
    TemplateTerm t;
    t.is_variable = r.boolean();
    t.variable = r.text();
    t.constant = r.u32();
    return t;
  });
  a.location = get_location(r);
  return a;
}
void put(Writer& w, const std::vector<AtomTemplate>& v) {
  put_all(w, v, [&](const AtomTemplate& a) { put(w, a); });
}
std::vector<AtomTemplate> get_templates(Reader& r) {
  return get_all<AtomTemplate>(r, 36, [&] { return get_template(r); });
}

void put_domain(Writer& w, const Domain& d) {
  w.text(d.name);
  put(w, d.location);
  put_all(w, d.role, [&](StateRole role) { w.boolean(role == StateRole::derived); });
  put(w, d.observed);
  put(w, d.declared_at);
  put_all(w, d.statics, [&](const StaticPredicate& s) {
    w.text(s.name);
    put(w, s.argument_types);
    put(w, s.location);
  });
  put_all(w, d.facts, [&](const StaticFact& f) {
    w.u64(f.predicate);
    put(w, f.arguments);
    put(w, f.location);
  });
  put_all(w, d.knowledge_base, [&](const SourceText& t) { put(w, t); });
  put_all(w, d.constraints, [&](const Constraint& c) {
    w.text(c.name);
    put(w, c.goal);
    put(w, c.location);
  });
  put_all(w, d.actions, [&](const ActionSchema& a) {
    w.u32(a.predicate);
    put_all(w, a.parameters, [&](const std::string& p) { w.text(p); });
    put(w, a.precondition);
    put_all(w, a.outcomes, [&](const OutcomeSchema& o) {
      w.f64(o.probability);
      put(w, o.add);
      put(w, o.del);
      put(w, o.location);
    });
    put(w, a.outcome_generator);
    put(w, a.location);
  });
  put_all(w, d.state_rewards, [&](const StateReward& s) {
    w.f64(s.value);
    put(w, s.condition);
    put(w, s.location);
  });
  put_all(w, d.action_rewards, [&](const ActionReward& a) {
    w.f64(a.value);
    w.u32(a.action);
    put(w, a.location);
  });
  put(w, d.goal);
  w.boolean(d.initial.uniform);
  put(w, d.initial.templates);
  put(w, d.initial.where);
  put_all(w, d.initial.states, [&](const std::pair<double, std::vector<AtomTemplate>>& s) {
    w.f64(s.first);
    put(w, s.second);
  });
  put(w, d.initial.location);
  w.f64(d.discount);
  w.u64(d.horizon);
  put_all(w, d.parameters, [&](const Parameter& p) {
    w.text(p.name);
    w.u32(p.type);
    w.u32(p.default_value);
    put(w, p.location);
  });
}

Domain get_domain(Reader& r, std::shared_ptr<model::Vocabulary> vocabulary) {
  Domain d;
  d.vocabulary = std::move(vocabulary);
  d.name = r.text();
  d.location = get_location(r);
  d.role = get_all<StateRole>(r, 1,
                              [&] { return r.boolean() ? StateRole::derived : StateRole::fluent; });
  d.observed = get_bools(r);
  d.declared_at = get_locations(r);
  d.statics = get_all<StaticPredicate>(r, 40, [&] {
    StaticPredicate s;
    s.name = r.text();
    s.argument_types = get_u32s(r);
    s.location = get_location(r);
    return s;
  });
  d.facts = get_all<StaticFact>(r, 40, [&] {
    StaticFact f;
    f.predicate = r.size();
    f.arguments = get_u32s(r);
    f.location = get_location(r);
    return f;
  });
  d.knowledge_base = get_all<SourceText>(r, 32, [&] { return get_text(r); });
  d.constraints = get_all<Constraint>(r, 56, [&] {
    Constraint c;
    c.name = r.text();
    c.goal = get_text(r);
    c.location = get_location(r);
    return c;
  });
  d.actions = get_all<ActionSchema>(r, 46, [&] {
    ActionSchema a;
    a.predicate = r.u32();
    a.parameters = get_all<std::string>(r, 8, [&] { return r.text(); });
    a.precondition = get_optional_text(r);
    a.outcomes = get_all<OutcomeSchema>(r, 48, [&] {
      OutcomeSchema o;
      o.probability = r.f64();
      o.add = get_templates(r);
      o.del = get_templates(r);
      o.location = get_location(r);
      return o;
    });
    a.outcome_generator = get_optional_text(r);
    a.location = get_location(r);
    return a;
  });
  d.state_rewards = get_all<StateReward>(r, 64, [&] {
    StateReward s;
    s.value = r.f64();
    s.condition = get_text(r);
    s.location = get_location(r);
    return s;
  });
  d.action_rewards = get_all<ActionReward>(r, 36, [&] {
    ActionReward a;
    a.value = r.f64();
    a.action = r.u32();
    a.location = get_location(r);
    return a;
  });
  d.goal = get_optional_text(r);
  d.initial.uniform = r.boolean();
  d.initial.templates = get_templates(r);
  d.initial.where = get_optional_text(r);
  d.initial.states = get_all<std::pair<double, std::vector<AtomTemplate>>>(r, 16, [&] {
    const double p = r.f64();
    return std::make_pair(p, get_templates(r));
  });
  d.initial.location = get_location(r);
  d.discount = r.f64();
  d.horizon = r.size();
  d.parameters = get_all<Parameter>(r, 40, [&] {
    Parameter p;
    p.name = r.text();
    p.type = r.u32();
    p.default_value = r.u32();
    p.location = get_location(r);
    return p;
  });
  return d;
}

// ------------------------------------------------------------------- task

void put_task(Writer& w, const CompiledTask& t) {
  w.text(t.domain_name);
  put_all(w, t.parameters, [&](const std::pair<std::string, std::string>& p) {
    w.text(p.first);
    w.text(p.second);
  });
  const model::TabularRmdpData& m = t.model.data();
  put_all(w, m.state_descriptions, [&](const model::StateDescription& s) {
    w.u64(s.size());
    for (const AtomId a : s.atoms()) w.u32(a);
  });
  put(w, m.action_descriptions);
  put(w, m.pair_offset);
  put(w, m.pair_action);
  put(w, m.outcome_offset);
  put(w, m.outcome_state);
  put(w, m.outcome_probability);
  put(w, m.outcome_reward);
  put(w, m.state_reward);
  put(w, m.goal);
  put(w, m.initial);
  w.f64(m.discount);
  w.u64(m.horizon);
  put(w, t.observed);
  const CompileStatistics& s = t.statistics;
  for (const std::size_t n :
       {s.states, s.ground_actions, s.pairs, s.transitions, s.constraint_checks})
    w.u64(n);
  w.f64(s.seconds);
}

CompiledTask get_task(Reader& r, const std::shared_ptr<model::Vocabulary>& vocabulary) {
  std::string name = r.text();
  auto parameters = get_all<std::pair<std::string, std::string>>(r, 16, [&] {
    std::string key = r.text();
    return std::make_pair(std::move(key), r.text());
  });
  model::TabularRmdpData m;
  m.state_atoms = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::state);
  m.action_atoms = std::make_shared<model::HerbrandBase>(vocabulary, model::PredicateKind::action);
  m.state_descriptions = get_all<model::StateDescription>(r, 8, [&] {
    std::vector<AtomId> atoms(r.count(4));
    for (auto& a : atoms) a = r.u32();
    return model::StateDescription(atoms);
  });
  m.action_descriptions = get_u32s(r);
  m.pair_offset = get_sizes(r);
  m.pair_action = get_u32s(r);
  m.outcome_offset = get_sizes(r);
  m.outcome_state = get_u32s(r);
  m.outcome_probability = get_doubles(r);
  m.outcome_reward = get_doubles(r);
  m.state_reward = get_doubles(r);
  m.goal = get_bools(r);
  m.initial = get_doubles(r);
  m.discount = r.f64();
  m.horizon = r.size();
  std::vector<bool> observed = get_bools(r);
  CompileStatistics s;
  s.states = r.size();
  s.ground_actions = r.size();
  s.pairs = r.size();
  s.transitions = r.size();
  s.constraint_checks = r.size();
  s.seconds = r.f64();
  return CompiledTask{{std::move(name), std::move(parameters), model::TabularRmdp(std::move(m)),
                       std::move(observed)},
                      s};
}

}  // namespace

std::string encode(const Domain& domain, const CompiledTask& task) {
  Writer w;
  put(w, *domain.vocabulary);
  put_domain(w, domain);
  put_task(w, task);
  return w.take();
}

DomainTask decode(std::string_view bytes) {
  Reader r(bytes);
  std::shared_ptr<model::Vocabulary> vocabulary = get_vocabulary(r);
  Domain domain = get_domain(r, vocabulary);
  CompiledTask task = get_task(r, vocabulary);
  r.finish();
  return DomainTask{std::move(domain), std::move(task)};
}

}  // namespace rmdp::domain
