#pragma once
// A canonical text of a checked domain and its compiled task: every field, numbers to the bit
// (hexadecimal floats), so that two compilations can be compared by one string equality.

#include <cstdio>
#include <sstream>
#include <string>

#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"

namespace rmdp::test {

inline std::string hex(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", x);
  return buffer;
}

inline std::string where(const domain::SourceLocation& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
}

inline std::string dump(const domain::AtomTemplate& a) {
  std::string out = std::to_string(a.predicate) + "(";
  for (const auto& t : a.arguments)
    out += (t.is_variable ? "?" + t.variable : std::to_string(t.constant)) + ",";
  return out + ")@" + where(a.location);
}

inline std::string dump(const std::optional<domain::SourceText>& t) {
  return t ? "[" + t->text + "]@" + where(t->start) : "none";
}

inline std::string supertypes_of(const model::Vocabulary& v, rmdp::TypeId t) {
  std::string out;
  for (rmdp::TypeId s : v.type(t).supertypes) out += (out.empty() ? "" : ",") + std::to_string(s);
  return out;
}

// A nested effect block, one statement a line, indented by its depth.
inline void dump(std::ostream& o, const std::vector<domain::EffectSchema>& effects, int depth) {
  for (const auto& e : effects) {
    o << std::string(static_cast<std::size_t>(2 * depth), ' ') << "effect "
      << static_cast<int>(e.kind) << " " << where(e.location) << " " << hex(e.reward) << " "
      << dump(std::optional<domain::SourceText>(e.condition));
    for (const auto& t : e.atoms) o << " " << dump(t);
    for (const auto& v : e.variables)
      o << " " << v.name << ":" << v.type << "@" << where(v.location);
    o << "\n";
    dump(o, e.effects, depth + 1);
    for (const auto& b : e.branches) {
      o << std::string(static_cast<std::size_t>(2 * depth + 1), ' ') << "branch "
        << hex(b.probability) << " " << where(b.location) << "\n";
      dump(o, b.effects, depth + 1);
    }
  }
}

inline std::string dump(const domain::Domain& d) {
  std::ostringstream o;
  const model::Vocabulary& v = *d.vocabulary;
  o << "domain " << d.name << " " << where(d.location) << "\n";
  for (rmdp::TypeId t = 0; t < v.num_types(); ++t)
    o << "type " << v.type(t).name << " "
      << (v.type(t).supertypes.empty() ? "-" : supertypes_of(v, t)) << "\n";
  for (rmdp::ConstantId c = 0; c < v.num_constants(); ++c)
    o << "constant " << v.constant(c).name << " " << v.constant(c).type << "\n";
  for (rmdp::PredicateId p = 0; p < v.num_predicates(); ++p) {
    o << "predicate " << v.predicate(p).name << " "
      << (v.predicate(p).kind == model::PredicateKind::action ? "A" : "S");
    for (auto t : v.predicate(p).argument_types) o << " " << t;
    o << "\n";
  }
  for (auto r : d.role) o << (r == domain::StateRole::derived ? "d" : "f");
  o << "\n";
  for (bool b : d.observed) o << b;
  o << "\n";
  for (const auto& l : d.declared_at) o << where(l) << " ";
  o << "\n";
  for (const auto& s : d.statics) {
    o << "static " << s.name << " " << where(s.location);
    for (auto t : s.argument_types) o << " " << t;
    o << "\n";
  }
  for (const auto& f : d.facts) {
    o << "fact " << f.predicate << " " << where(f.location);
    for (auto c : f.arguments) o << " " << c;
    o << "\n";
  }
  for (const auto& k : d.knowledge_base)
    o << "kb " << dump(std::optional<domain::SourceText>(k)) << "\n";
  for (const auto& c : d.constraints)
    o << "constraint " << c.name << " " << where(c.location) << " "
      << dump(std::optional<domain::SourceText>(c.goal)) << "\n";
  for (const auto& a : d.actions) {
    o << "action " << a.predicate << " " << where(a.location) << " pre " << dump(a.precondition)
      << " gen " << dump(a.outcome_generator) << (a.guarded ? " guarded" : "");
    for (const auto& p : a.parameters) o << " " << p;
    o << "\n";
    for (const auto& out : a.outcomes) {
      o << "  outcome " << hex(out.probability) << " " << where(out.location);
      for (const auto& t : out.add) o << " +" << dump(t);
      for (const auto& t : out.del) o << " -" << dump(t);
      o << "\n";
      dump(o, out.effects, 2);
    }
  }
  for (const auto& r : d.state_rewards)
    o << "reward " << hex(r.value) << " " << where(r.location) << " "
      << dump(std::optional<domain::SourceText>(r.condition)) << "\n";
  for (const auto& r : d.action_rewards) {
    o << "action reward " << hex(r.value) << " " << r.action << " " << where(r.location) << " "
      << dump(r.condition);
    for (const auto& t : r.arguments)
      o << " " << (t.is_variable ? "?" + t.variable : std::to_string(t.constant));
    o << "\n";
  }
  o << "goal " << dump(d.goal) << "\n";
  for (const auto& t : d.terminals)
    o << "terminal " << dump(std::optional<domain::SourceText>(t)) << "\n";
  o << "initial " << d.initial.uniform << " " << where(d.initial.location) << " "
    << dump(d.initial.where);
  for (const auto& t : d.initial.templates) o << " " << dump(t);
  for (const auto& [p, ts] : d.initial.states) {
    o << " | " << hex(p);
    for (const auto& t : ts) o << " " << dump(t);
  }
  o << "\ndiscount " << hex(d.discount) << " horizon " << d.horizon << "\n";
  for (const auto& p : d.parameters)
    o << "parameter " << p.name << " " << p.type << " " << p.default_value << " "
      << where(p.location) << " " << static_cast<int>(p.kind) << " " << hex(p.value) << "\n";
  return o.str();
}

/// The task without its compile time (which differs between two compilations).
inline std::string dump(const domain::CompiledTask& t) {
  std::ostringstream o;
  o << "task " << t.domain_name << "\n";
  for (const auto& [k, v] : t.parameters) o << k << "=" << v << "\n";
  for (bool b : t.observed) o << b;
  o << "\n";
  const auto& s = t.statistics;
  o << s.states << " " << s.ground_actions << " " << s.pairs << " " << s.transitions << " "
    << s.constraint_checks << "\n";
  const model::TabularRmdp& m = t.model;
  o << hex(m.discount()) << " " << m.horizon() << " " << m.has_transition_rewards() << "\n";
  for (rmdp::ActionId a = 0; a < m.num_actions(); ++a) o << "a " << m.action_name(a) << "\n";
  for (rmdp::StateId st = 0; st < m.num_states(); ++st) {
    o << "s " << m.state_name(st) << " r " << hex(m.state_reward(st)) << " g " << m.is_goal(st)
      << " t " << m.is_terminal(st) << " b0 " << hex(m.initial_distribution()[st]) << "\n";
    for (std::size_t k = 0; k < m.allowed_actions(st).size(); ++k) {
      o << "  " << m.allowed_actions(st)[k] << ":";
      for (const model::Outcome& out : m.outcomes(m.pair_begin(st) + k))
        o << " " << out.state << "/" << hex(out.probability) << "/" << hex(out.reward);
      o << "\n";
    }
  }
  return o.str();
}

}  // namespace rmdp::test
