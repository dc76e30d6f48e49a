#include "rmdp/domain/compiler.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include <boost/container_hash/hash.hpp>

#include "rmdp/core/error.hpp"
#include "rmdp/kb/engine.hpp"

namespace rmdp::domain {
namespace {

using core::AtomId;
using core::ConstantId;
using core::PredicateId;

std::string quote(const std::string& atom) {
  std::string out = "'";
  for (char c : atom) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}

bool is_integer_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

// Fluent sets are the identity of a state: sorted atom ids.
using FluentSet = std::vector<AtomId>;
struct FluentSetHash {
  std::size_t operator()(const FluentSet& s) const { return boost::hash_range(s.begin(), s.end()); }
};

struct Transition {
  AtomId action;  // in the action Herbrand base
  std::size_t next;
  double probability;
  double reward;
};

class Compiler {
 public:
  Compiler(const Domain& d, const TaskAssignment& task, const CompileOptions& options)
      : d_(d), v_(*d.vocabulary), options_(options), engine_(kb::Engine::instance()) {
    limits_.time_limit = options.time_limit;
    static std::atomic<unsigned> counter{0};
    module_ = "rmdp_" + std::to_string(counter++);
    resolve_parameters(task);
  }

  ~Compiler() {
    try {
      engine_.unload(module_);
    } catch (...) {
    }
  }

  CompiledTask run() {
    const auto start = std::chrono::steady_clock::now();
    states_ = std::make_shared<core::HerbrandBase>(d_.vocabulary, core::PredicateKind::state);
    actions_ = std::make_shared<core::HerbrandBase>(d_.vocabulary, core::PredicateKind::action);
    intern_symbols();
    load_program();
    explore();
    CompiledTask out{d_.name, parameter_values_, build(), d_.observed, statistics_};
    out.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

 private:
  // ---- task parameters -------------------------------------------------------------------------
  void resolve_parameters(const TaskAssignment& task) {
    std::vector<ConstantId> value;
    for (const Parameter& p : d_.parameters) value.push_back(p.default_value);
    for (const auto& [name, text] : task) {
      auto it = std::find_if(d_.parameters.begin(), d_.parameters.end(), [&wanted = name](const Parameter& p) { return p.name == wanted; });
      if (it == d_.parameters.end()) {
        std::vector<std::string> names;
        for (const Parameter& p : d_.parameters) names.push_back(p.name);
        throw Error("--task " + name + "=" + text + ": the domain '" + d_.name + "' has no task parameter '" + name + "' (" +
                    (names.empty() ? std::string("it has no parameters") : "its parameters: " + join(names, ", ")) + ")");
      }
      auto c = v_.find_constant(text);
      if (!c || !v_.is_subtype(v_.constant(*c).type, it->type))
        throw Error("--task " + name + "=" + text + ": '" + text + "' is not a constant of type '" + v_.type(it->type).name + "'");
      value[static_cast<std::size_t>(it - d_.parameters.begin())] = *c;
    }
    for (std::size_t i = 0; i < d_.parameters.size(); ++i)
      parameter_values_.emplace_back(d_.parameters[i].name, v_.constant(value[i]).name);
  }

  // ---- Prolog program --------------------------------------------------------------------------
  std::string prolog_constant(ConstantId c) const {
    const std::string& name = v_.constant(c).name;
    return is_integer_name(name) ? std::to_string(std::stoll(name)) : quote(name);
  }

  std::string prolog_term(const TemplateTerm& t) const { return t.is_variable ? t.variable : prolog_constant(t.constant); }

  std::string prolog_atom(PredicateId p, const std::vector<std::string>& args) const {
    const std::string name = quote(v_.predicate(p).name);
    return args.empty() ? name : name + "(" + join(args, ", ") + ")";
  }

  std::string prolog_template(const AtomTemplate& t) const {
    std::vector<std::string> args;
    for (const TemplateTerm& a : t.arguments) args.push_back(prolog_term(a));
    return prolog_atom(t.predicate, args);
  }

  std::string indicator(PredicateId p) const {
    return quote(v_.predicate(p).name) + "/" + std::to_string(v_.predicate(p).arity());
  }

  // The generated facts: types as unary predicates, static facts, task parameters.
  std::string facts_text() const {
    std::ostringstream out;
    for (core::TypeId t = 0; t < v_.num_types(); ++t) {
      out << ":- dynamic(" << quote(v_.type(t).name) << "/1).\n";
      for (ConstantId c : v_.constants_of(t)) out << quote(v_.type(t).name) << "(" << prolog_constant(c) << ").\n";
    }
    for (const StaticPredicate& s : d_.statics)
      out << ":- dynamic(" << quote(s.name) << "/" << s.argument_types.size() << ").\n";
    for (const StaticFact& f : d_.facts) {
      std::vector<std::string> args;
      for (ConstantId c : f.arguments) args.push_back(prolog_constant(c));
      out << quote(d_.statics[f.predicate].name) << (args.empty() ? "" : "(" + join(args, ", ") + ")") << ".\n";
    }
    out << ":- dynamic(param/2).\n";
    for (std::size_t i = 0; i < d_.parameters.size(); ++i)
      out << "param(" << quote(d_.parameters[i].name) << ", "
          << prolog_constant(*v_.find_constant(parameter_values_[i].second)) << ").\n";
    return out.str();
  }

  // A clause whose body is user text: the head and any guards go on the text's first line so that
  // Prolog reports the lines of the .rmdp file.
  void add_clause(const std::string& head, const std::string& guards, const SourceText& body) {
    std::string text = head + " :- " + guards + (guards.empty() ? "" : ", ") + "(" + body.text + "\n).\n";
    generated_.push_back({std::move(text), body.start});
  }

  static std::vector<std::string> variables_of(const std::vector<const AtomTemplate*>& atoms,
                                               const std::vector<std::string>& exclude) {
    std::vector<std::string> out;
    for (const AtomTemplate* a : atoms)
      for (const TemplateTerm& t : a->arguments)
        if (t.is_variable && std::find(exclude.begin(), exclude.end(), t.variable) == exclude.end() &&
            std::find(out.begin(), out.end(), t.variable) == out.end())
          out.push_back(t.variable);
    return out;
  }

  void load_program() {
    std::vector<std::string> fluent_indicators;
    for (PredicateId p : d_.fluents()) fluent_indicators.push_back(v_.predicate(p).name + "/" + std::to_string(v_.predicate(p).arity()));
    engine_.declare_dynamic(module_, fluent_indicators);

    const SourceText always{"true", d_.location};
    add_clause("'$rmdp_goal'", "", d_.goal ? *d_.goal : always);
    for (std::size_t i = 0; i < d_.constraints.size(); ++i)
      add_clause("'$rmdp_violated'(" + std::to_string(i) + ")", "", d_.constraints[i].goal);
    for (std::size_t i = 0; i < d_.state_rewards.size(); ++i)
      add_clause("'$rmdp_reward'(" + std::to_string(i) + ")", "", d_.state_rewards[i].condition);
    for (std::size_t k = 0; k < d_.actions.size(); ++k) {
      const ActionSchema& a = d_.actions[k];
      const core::Predicate& pred = v_.predicate(a.predicate);
      std::vector<std::string> guards;
      for (std::size_t i = 0; i < a.parameters.size(); ++i)
        guards.push_back(quote(v_.type(pred.argument_types[i]).name) + "(" + a.parameters[i] + ")");
      const SourceText pre = a.precondition ? *a.precondition : SourceText{"true", a.location};
      std::string head_args = join(a.parameters, ", ");
      if (a.outcome_generator) {
        // findall keeps repeated solutions (the state query's results are a set): each solution is
        // one outcome, and equal outcomes are merged by adding their probabilities.
        SourceText body{"(" + pre.text + "\n), findall(o(Prob, Add, Del), (" + a.outcome_generator->text + "\n), Outcomes)",
                        pre.start};
        add_clause("'$rmdp_gen_" + std::to_string(k) + "'(" + head_args + (head_args.empty() ? "" : ", ") + "Outcomes)",
                   join(guards, ", "), body);
        derived_goals_.push_back("$rmdp_gen_" + std::to_string(k) + "/" + std::to_string(a.parameters.size() + 1));
      } else {
        std::vector<const AtomTemplate*> effects;
        for (const OutcomeSchema& o : a.outcomes) {
          for (const AtomTemplate& t : o.add) effects.push_back(&t);
          for (const AtomTemplate& t : o.del) effects.push_back(&t);
        }
        bound_[k] = variables_of(effects, a.parameters);
        std::vector<std::string> all = a.parameters;
        all.insert(all.end(), bound_[k].begin(), bound_[k].end());
        const std::string head = "'$rmdp_act_" + std::to_string(k) + "'" + (all.empty() ? "" : "(" + join(all, ", ") + ")");
        add_clause(head, join(guards, ", "), pre);
        derived_goals_.push_back("$rmdp_act_" + std::to_string(k) + "/" + std::to_string(all.size()));
      }
    }
    if (d_.initial.uniform) {
      const SourceText where = d_.initial.where ? *d_.initial.where : SourceText{"true", d_.initial.location};
      std::vector<const AtomTemplate*> atoms;
      for (const AtomTemplate& t : d_.initial.templates) atoms.push_back(&t);
      initial_variables_ = variables_of(atoms, {});
      add_clause("'$rmdp_initial'(" + join(initial_variables_, ", ") + (initial_variables_.empty() ? "ok" : "") + ")", "", where);
    }

    const std::string facts = facts_text();
    const std::string facts_name = "<" + d_.name + ": types, facts and parameters>";
    std::vector<kb::Source> sources;  // views: the texts and names above and in d_ outlive the consult
    sources.push_back({facts, facts_name, 1});
    for (const SourceText& s : d_.knowledge_base) sources.push_back({s.text, s.start.file, static_cast<int>(s.start.line)});
    for (const auto& [text, start] : generated_) sources.push_back({text, start.file, static_cast<int>(start.line)});
    engine_.consult(module_, sources, limits_);

    std::vector<std::string> derived;
    for (PredicateId p : d_.derived()) derived.push_back(v_.predicate(p).name + "/" + std::to_string(v_.predicate(p).arity()));
    derived.push_back("$rmdp_goal/0");
    if (!d_.constraints.empty()) derived.push_back("$rmdp_violated/1");
    if (!d_.state_rewards.empty()) derived.push_back("$rmdp_reward/1");
    derived.insert(derived.end(), derived_goals_.begin(), derived_goals_.end());
    state_query_.emplace(engine_.state_query(module_, fluent_indicators, derived));
  }

  // ---- symbols ---------------------------------------------------------------------------------
  void intern_symbols() {
    for (ConstantId c = 0; c < v_.num_constants(); ++c) {
      const std::string& name = v_.constant(c).name;
      if (is_integer_name(name)) {
        integer_constant_[std::stoll(name)] = c;
        constant_value_.push_back(kb::Constant::integer(std::stoll(name)));
      } else {
        const kb::Symbol s = engine_.symbol(name);
        symbol_constant_[s.handle()] = c;
        constant_value_.push_back(s);
      }
    }
    for (PredicateId p = 0; p < v_.num_predicates(); ++p) {
      const kb::Symbol s = engine_.symbol(v_.predicate(p).name);
      predicate_symbol_.push_back(s);
      symbol_predicate_[s.handle()] = p;
    }
    for (std::size_t k = 0; k < d_.actions.size(); ++k) {
      action_symbol_[engine_.symbol("$rmdp_act_" + std::to_string(k)).handle()] = k;
      generator_symbol_[engine_.symbol("$rmdp_gen_" + std::to_string(k)).handle()] = k;
    }
    goal_symbol_ = engine_.symbol("$rmdp_goal").handle();
    violated_symbol_ = engine_.symbol("$rmdp_violated").handle();
    reward_symbol_ = engine_.symbol("$rmdp_reward").handle();
  }

  std::optional<ConstantId> constant_of(const kb::Constant& c) const {
    if (c.is_integer()) {
      auto it = integer_constant_.find(c.as_integer());
      if (it == integer_constant_.end()) return std::nullopt;
      return it->second;
    }
    auto it = symbol_constant_.find(c.symbol().handle());
    if (it == symbol_constant_.end()) return std::nullopt;
    return it->second;
  }

  std::optional<ConstantId> constant_of(const kb::Value& value) const {
    if (value.kind() == kb::Value::Kind::integer) {
      auto it = integer_constant_.find(value.as_integer());
      if (it != integer_constant_.end()) return it->second;
    } else if (value.kind() == kb::Value::Kind::atom) {
      auto c = v_.find_constant(value.name());
      if (c) return c;
    }
    return std::nullopt;
  }

  // ---- state expansion -------------------------------------------------------------------------
  std::string describe(const FluentSet& fluents) const { return to_string(core::StateDescription(fluents), *states_); }

  // Id of a computed state atom; `what` says where it came from for the error.
  AtomId atom_id(PredicateId p, const std::vector<ConstantId>& args, const SourceLocation& at, const std::string& what) const {
    try {
      return states_->id({p, args});
    } catch (const core::VocabularyError& e) {
      throw DomainError(at, what + " is ill-typed: " + e.what());
    }
  }

  AtomId instantiate(const AtomTemplate& t, const std::map<std::string, ConstantId>& binding, const std::string& action) const {
    std::vector<ConstantId> args;
    for (const TemplateTerm& a : t.arguments) {
      if (!a.is_variable) {
        args.push_back(a.constant);
        continue;
      }
      auto it = binding.find(a.variable);
      if (it == binding.end())
        throw DomainError(t.location, "variable " + a.variable + " of " + action + " is not bound by the precondition");
      args.push_back(it->second);
    }
    return atom_id(t.predicate, args, t.location, "effect atom of " + action);
  }

  // The fluent set of a computed effect list (kb::Value list of atoms).
  std::vector<AtomId> effect_atoms(const kb::Value& list, const ActionSchema& a, const std::string& action) const {
    if (list.kind() != kb::Value::Kind::list)
      throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " must bind Add and Del to lists, got " + list.to_string());
    std::vector<AtomId> out;
    for (const kb::Value& atom : list.args()) {
      auto p = (atom.kind() == kb::Value::Kind::atom || atom.kind() == kb::Value::Kind::compound) ? v_.find_predicate(atom.name())
                                                                                                   : std::nullopt;
      if (!p || v_.predicate(*p).kind != core::PredicateKind::state || d_.role[*p] != StateRole::fluent)
        throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " name " + atom.to_string() + ", which is not a fluent atom");
      std::vector<ConstantId> args;
      for (const kb::Value& x : atom.args()) {
        auto c = constant_of(x);
        if (!c) throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " hold " + atom.to_string() + ": '" + x.to_string() + "' is not a constant");
        args.push_back(*c);
      }
      out.push_back(atom_id(*p, args, a.outcome_generator->start, "outcome atom " + atom.to_string() + " of " + action));
    }
    return out;
  }

  std::size_t intern_state(FluentSet fluents) {
    auto [it, fresh] = index_.emplace(std::move(fluents), fluent_sets_.size());
    if (fresh) {
      if (fluent_sets_.size() >= options_.max_states)
        throw Error("domain '" + d_.name + "': more than " + std::to_string(options_.max_states) + " reachable states");
      fluent_sets_.push_back(it->first);
      queue_.push_back(it->second);
      descriptions_.emplace_back();
      rewards_.push_back(0.0);
      goals_.push_back(false);
      transitions_.emplace_back();
    }
    return it->second;
  }

  FluentSet apply(const FluentSet& fluents, std::vector<AtomId> add, std::vector<AtomId> del) const {
    std::sort(del.begin(), del.end());
    FluentSet next;
    for (AtomId a : fluents)
      if (!std::binary_search(del.begin(), del.end(), a)) next.push_back(a);
    next.insert(next.end(), add.begin(), add.end());
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    return next;
  }

  std::string action_name(std::size_t k, const std::vector<ConstantId>& args) const {
    return actions_->to_string(actions_->id({d_.actions[k].predicate, args}));
  }

  void expand(std::size_t s) {
    const FluentSet fluents = fluent_sets_[s];
    std::vector<kb::GroundAtom> state;
    for (AtomId id : fluents) {
      const core::Atom atom = states_->atom(id);
      kb::GroundAtom g{predicate_symbol_[atom.predicate], {}};
      for (ConstantId c : atom.arguments) g.args.push_back(constant_value_[c]);
      state.push_back(std::move(g));
    }
    state_query_->evaluate(state, atoms_, terms_, limits_);

    std::vector<AtomId> description(fluents.begin(), fluents.end());
    bool goal = false;
    double reward = 0.0;
    // Listed outcomes: per ground action the bound variables of its (unique) solution.
    std::map<std::pair<std::size_t, std::vector<ConstantId>>, std::vector<ConstantId>> listed;
    // Violations first: a state that breaks B is reported before anything else about it.
    for (const kb::GroundAtom& g : atoms_)
      if (g.predicate.handle() == violated_symbol_) {
        const Constraint& c = d_.constraints[static_cast<std::size_t>(g.args[0].as_integer())];
        throw DomainError(c.location, "integrity constraint '" + c.name + "' is violated in the reachable state " + describe(fluents));
      }
    for (const kb::GroundAtom& g : atoms_) {
      const std::uintptr_t h = g.predicate.handle();
      auto constants = [&] {
        std::vector<ConstantId> args;
        for (const kb::Constant& c : g.args) {
          auto id = constant_of(c);
          if (!id)
            throw Error("domain '" + d_.name + "': " + engine_.to_string(g) +
                        " holds a term that is not a constant of the domain (in state " + describe(fluents) + ")");
          args.push_back(*id);
        }
        return args;
      };
      if (h == goal_symbol_) {
        goal = true;
      } else if (h == reward_symbol_) {
        reward += d_.state_rewards[static_cast<std::size_t>(g.args[0].as_integer())].value;
      } else if (auto a = action_symbol_.find(h); a != action_symbol_.end()) {
        const std::size_t k = a->second, m = d_.actions[k].parameters.size();
        const std::vector<ConstantId> args = constants();
        std::vector<ConstantId> params(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(m));
        std::vector<ConstantId> bound(args.begin() + static_cast<std::ptrdiff_t>(m), args.end());
        auto [it, fresh] = listed.emplace(std::make_pair(k, params), bound);
        if (!fresh && it->second != bound)
          throw DomainError(d_.actions[k].location, "the precondition of " + action_name(k, params) +
                                                        " binds its effect variables in two ways in state " + describe(fluents) +
                                                        ": the effects must be determined by the action");
      } else if (auto p = symbol_predicate_.find(h); p != symbol_predicate_.end()) {
        description.push_back(atom_id(p->second, constants(), d_.declared_at[p->second], "derived atom " + engine_.to_string(g)));
      }
    }
    std::sort(description.begin(), description.end());
    descriptions_[s] = core::StateDescription(description);
    rewards_[s] = reward;
    goals_[s] = goal;
    statistics_.constraint_checks += d_.constraints.size();
    if (goal) return;  // absorbing: the episode ends on entry

    for (const auto& [key, bound] : listed) {
      const auto& [k, params] = key;
      const ActionSchema& a = d_.actions[k];
      std::map<std::string, ConstantId> binding;
      for (std::size_t i = 0; i < params.size(); ++i) binding[a.parameters[i]] = params[i];
      for (std::size_t i = 0; i < bound.size(); ++i) binding[bound_[k][i]] = bound[i];
      const std::string name = action_name(k, params);
      const AtomId action = actions_->id({a.predicate, params});
      for (const OutcomeSchema& o : a.outcomes) {
        std::vector<AtomId> add, del;
        for (const AtomTemplate& t : o.add) add.push_back(instantiate(t, binding, name));
        for (const AtomTemplate& t : o.del) del.push_back(instantiate(t, binding, name));
        add_transition(s, action, apply(fluents, add, del), o.probability);
      }
    }
    // Computed outcomes, grouped by ground action.
    std::map<std::pair<std::size_t, std::vector<ConstantId>>, std::vector<const kb::Value*>> generated;
    for (const kb::Value& t : terms_) {
      const kb::Symbol functor = engine_.symbol(t.name());
      if (auto listed_action = action_symbol_.find(functor.handle()); listed_action != action_symbol_.end()) {
        // An effect variable left unbound by the precondition.
        const std::size_t k = listed_action->second, m = d_.actions[k].parameters.size();
        for (std::size_t i = m; i < t.args().size(); ++i)
          if (t.args()[i].is_variable())
            throw DomainError(d_.actions[k].location, "variable " + bound_[k][i - m] + " of " + v_.predicate(d_.actions[k].predicate).name +
                                                          " is not bound by the precondition (in state " + describe(fluents) + ")");
        throw DomainError(d_.actions[k].location, "the precondition of " + v_.predicate(d_.actions[k].predicate).name +
                                                      " binds a parameter or effect variable to " + t.to_string() + ", not to constants");
      }
      auto it = generator_symbol_.find(functor.handle());
      if (it == generator_symbol_.end()) throw Error("domain '" + d_.name + "': derived result " + t.to_string() + " is not a flat ground atom");
      const std::size_t k = it->second, m = d_.actions[k].parameters.size();
      std::vector<ConstantId> params;
      for (std::size_t i = 0; i < m; ++i) {
        auto c = constant_of(t.args()[i]);
        if (!c) throw Error("domain '" + d_.name + "': " + t.to_string() + ": not a constant of the domain");
        params.push_back(*c);
      }
      generated[{k, params}].push_back(&t);
    }
    for (const auto& [key, rows] : generated) {
      const auto& [k, params] = key;
      const ActionSchema& a = d_.actions[k];
      const std::size_t m = a.parameters.size();
      const std::string name = action_name(k, params);
      if (rows.size() > 1)
        throw DomainError(a.location, "the precondition of " + name + " has several solutions that compute different outcomes in state " +
                                          describe(fluents) + ": the outcomes must be determined by the action");
      const AtomId action = actions_->id({a.predicate, params});
      const kb::Value& outcomes = rows.front()->args()[m];
      if (outcomes.kind() != kb::Value::Kind::list || outcomes.args().empty())
        throw DomainError(a.outcome_generator->start, "the outcomes of " + name + " have no solution in state " + describe(fluents) +
                                                          " although its precondition holds");
      double total = 0.0;
      for (const kb::Value& o : outcomes.args()) {
        const kb::Value& prob = o.args()[0];
        double p = 0.0;
        if (prob.kind() == kb::Value::Kind::integer) p = static_cast<double>(prob.as_integer());
        else if (prob.kind() == kb::Value::Kind::floating) p = prob.as_floating();
        else throw DomainError(a.outcome_generator->start, "the outcomes of " + name + " bind Prob to " + prob.to_string() + ", not a number");
        if (!(p >= 0.0 && p <= 1.0))
          throw DomainError(a.outcome_generator->start, "the outcomes of " + name + " have probability " + prob.to_string() + ", not in [0, 1]");
        total += p;
        add_transition(s, action, apply(fluents, effect_atoms(o.args()[1], a, name), effect_atoms(o.args()[2], a, name)), p);
      }
      if (std::abs(total - 1.0) > 1e-9)
        throw DomainError(a.outcome_generator->start, "the outcome probabilities of " + name + " sum to " + std::to_string(total) +
                                                          ", expected 1, in state " + describe(fluents));
    }
  }

  void add_transition(std::size_t s, AtomId action, FluentSet next, double probability) {
    if (probability == 0.0) return;
    double reward = 0.0;
    for (const ActionReward& r : d_.action_rewards)
      if (actions_->predicate_of(action) == r.action) reward += r.value;
    const std::size_t n = intern_state(std::move(next));
    transitions_[s].push_back({action, n, probability, reward});
  }

  void initial_states() {
    std::vector<std::pair<FluentSet, double>> initial;
    if (d_.initial.uniform) {
      const std::string goal = "'$rmdp_initial'(" + join(initial_variables_, ", ") + (initial_variables_.empty() ? "ok" : "") + ")";
      const kb::Solutions rows = engine_.query_all(module_, goal, limits_);
      std::set<FluentSet> distinct;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        std::map<std::string, ConstantId> binding;
        for (const std::string& var : initial_variables_) {
          const kb::Value& x = rows.at(r, var);
          auto c = constant_of(x);
          if (!c) throw DomainError(d_.initial.location, "the initial condition binds " + var + " to " + x.to_string() + ", which is not a constant");
          binding[var] = *c;
        }
        FluentSet set;
        for (const AtomTemplate& t : d_.initial.templates) set.push_back(instantiate(t, binding, "the initial distribution"));
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
        distinct.insert(std::move(set));
      }
      for (const FluentSet& set : distinct) initial.emplace_back(set, 1.0 / static_cast<double>(distinct.size()));
    } else {
      for (const auto& [p, atoms] : d_.initial.states) {
        FluentSet set;
        for (const AtomTemplate& t : atoms) set.push_back(instantiate(t, {}, "the initial distribution"));
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
        initial.emplace_back(std::move(set), p);
      }
    }
    if (initial.empty())
      throw DomainError(d_.initial.location, "the reachable state space is empty: no state satisfies the initial condition");
    for (auto& [set, p] : initial) {
      const std::size_t s = intern_state(set);
      if (initial_.size() <= s) initial_.resize(s + 1, 0.0);
      initial_[s] += p;
    }
  }

  void explore() {
    initial_states();
    while (!queue_.empty()) {
      const std::size_t s = queue_.front();
      queue_.pop_front();
      expand(s);
    }
  }

  core::TabularRmdp build() {
    // Ground actions numbered by their atom id: independent of the search order.
    std::vector<AtomId> action_atoms;
    for (const auto& row : transitions_)
      for (const Transition& t : row) action_atoms.push_back(t.action);
    std::sort(action_atoms.begin(), action_atoms.end());
    action_atoms.erase(std::unique(action_atoms.begin(), action_atoms.end()), action_atoms.end());

    core::TabularRmdpBuilder builder(states_, actions_);
    for (std::size_t s = 0; s < fluent_sets_.size(); ++s) builder.add_state(descriptions_[s], rewards_[s], goals_[s]);
    for (AtomId a : action_atoms) builder.add_action(a);
    std::set<std::pair<std::size_t, AtomId>> pairs;
    for (std::size_t s = 0; s < transitions_.size(); ++s)
      for (const Transition& t : transitions_[s]) {
        const auto a = static_cast<core::ActionId>(std::lower_bound(action_atoms.begin(), action_atoms.end(), t.action) - action_atoms.begin());
        builder.add_transition(static_cast<core::StateId>(s), a, static_cast<core::StateId>(t.next), t.probability, t.reward);
        pairs.emplace(s, t.action);
        ++statistics_.transitions;
      }
    initial_.resize(fluent_sets_.size(), 0.0);
    builder.set_initial(initial_);
    builder.set_discount(d_.discount);
    builder.set_horizon(d_.horizon);
    core::TabularRmdp model = builder.build();
    statistics_.states = model.num_states();
    statistics_.ground_actions = model.num_actions();
    statistics_.pairs = model.num_pairs();
    statistics_.transitions = model.num_transitions();
    return model;
  }

  const Domain& d_;
  const core::Vocabulary& v_;
  CompileOptions options_;
  kb::Engine& engine_;
  kb::QueryOptions limits_;
  std::string module_;
  std::vector<std::pair<std::string, std::string>> parameter_values_;
  std::shared_ptr<core::HerbrandBase> states_, actions_;

  std::vector<std::pair<std::string, SourceLocation>> generated_;
  std::vector<std::string> derived_goals_;
  std::map<std::size_t, std::vector<std::string>> bound_;  // per listed action: effect variables
  std::vector<std::string> initial_variables_;
  std::optional<kb::StateQuery> state_query_;

  std::vector<kb::Constant> constant_value_;
  std::vector<kb::Symbol> predicate_symbol_;
  std::unordered_map<std::uintptr_t, ConstantId> symbol_constant_;
  std::unordered_map<std::int64_t, ConstantId> integer_constant_;
  std::unordered_map<std::uintptr_t, PredicateId> symbol_predicate_;
  std::unordered_map<std::uintptr_t, std::size_t> action_symbol_, generator_symbol_;
  std::uintptr_t goal_symbol_ = 0, violated_symbol_ = 0, reward_symbol_ = 0;

  std::unordered_map<FluentSet, std::size_t, FluentSetHash> index_;
  std::vector<FluentSet> fluent_sets_;
  std::deque<std::size_t> queue_;
  std::vector<core::StateDescription> descriptions_;
  std::vector<double> rewards_;
  std::vector<bool> goals_;
  std::vector<std::vector<Transition>> transitions_;
  std::vector<double> initial_;
  std::vector<kb::GroundAtom> atoms_;
  std::vector<kb::Value> terms_;
  CompileStatistics statistics_;
};

}  // namespace

std::pair<std::string, std::string> parse_task_flag(const std::string& flag) {
  const auto eq = flag.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == flag.size())
    throw Error("--task " + flag + ": expected name=value (e.g. --task goal=c81)");
  return {flag.substr(0, eq), flag.substr(eq + 1)};
}

CompiledTask compile(const Domain& domain, const TaskAssignment& task, const CompileOptions& options) {
  return Compiler(domain, task, options).run();
}

}  // namespace rmdp::domain
