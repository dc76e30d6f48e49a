#include "rmdp/2_front_end/domain/compiler.hpp"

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

#include "kb_messages.hpp"
#include "rmdp/1_model/model/model_error.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"

namespace rmdp::domain {
namespace {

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

std::string where(const SourceLocation& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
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
    messages_ = KbMessages(module_);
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
    try {
      states_ = std::make_shared<model::HerbrandBase>(d_.vocabulary, model::PredicateKind::state);
      actions_ = std::make_shared<model::HerbrandBase>(d_.vocabulary, model::PredicateKind::action);
    } catch (const model::VocabularyError& e) {
      // Too many ground atoms: at the declaration of the predicate the message names, if any.
      SourceLocation at = d_.location;
      for (PredicateId p = 0; p < v_.num_predicates(); ++p)
        if (std::string(e.what()).find("'" + v_.predicate(p).name + "'") != std::string::npos)
          at = d_.declared_at[p];
      throw DomainError(at, e.what());
    }
    intern_symbols();
    try {
      load_program();
    } catch (const kb::Error& e) {
      messages_.rethrow(e);
    }
    std::optional<CompiledTask> out;
    try {
      explore();
      out.emplace(CompiledTask{{d_.name, parameter_values_, build(), d_.observed}, statistics_});
    } catch (const std::bad_alloc&) {
      // Release the search's memory first: the message needs some.
      const std::size_t states = fluent_sets_.size();
      const std::uint64_t estimate =
          CompileMemoryModel::estimate(states, atom_count_, transition_count_);
      release();
      fail_at_domain(
          "out of memory after " + std::to_string(states) + " states and " +
          std::to_string(transition_count_) + " transitions (about " + bytes(estimate) +
          " by the compiler's estimate); lower memory_budget or max_states to stop earlier");
    }
    out->statistics.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(*out);
  }

 private:
  // ---- task parameters -------------------------------------------------------------------------
  void resolve_parameters(const TaskAssignment& task) {
    std::vector<ConstantId> value;
    for (const Parameter& p : d_.parameters) value.push_back(p.default_value);
    for (const auto& [name, text] : task) {
      auto it = std::find_if(d_.parameters.begin(), d_.parameters.end(),
                             [&wanted = name](const Parameter& p) { return p.name == wanted; });
      if (it == d_.parameters.end()) {
        std::vector<std::string> names;
        for (const Parameter& p : d_.parameters) names.push_back(p.name);
        throw Error("--task " + name + "=" + text + ": the domain '" + d_.name +
                    "' has no task parameter '" + name + "' (" +
                    (names.empty() ? std::string("it has no parameters")
                                   : "its parameters: " + join(names, ", ")) +
                    ")");
      }
      auto c = v_.find_constant(text);
      if (!c || !v_.is_subtype(v_.constant(*c).type, it->type))
        throw Error("--task " + name + "=" + text + ": '" + text + "' is not a constant of type '" +
                    v_.type(it->type).name + "'");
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

  std::string prolog_term(const TemplateTerm& t) const {
    return t.is_variable ? t.variable : prolog_constant(t.constant);
  }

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

  // The generated facts: types as unary predicates, static facts, task parameters.  Declared
  // discontiguous, not dynamic: each predicate exists even without facts, and stays static, so
  // that KB code cannot assert or retract them.
  std::string facts_text() const {
    std::ostringstream out;
    for (TypeId t = 0; t < v_.num_types(); ++t) {
      out << ":- discontiguous(" << quote(v_.type(t).name) << "/1).\n";
      for (ConstantId c : v_.constants_of(t))
        out << quote(v_.type(t).name) << "(" << prolog_constant(c) << ").\n";
    }
    for (const StaticPredicate& s : d_.statics)
      out << ":- discontiguous(" << quote(s.name) << "/" << s.argument_types.size() << ").\n";
    for (const StaticFact& f : d_.facts) {
      std::vector<std::string> args;
      for (ConstantId c : f.arguments) args.push_back(prolog_constant(c));
      out << quote(d_.statics[f.predicate].name)
          << (args.empty() ? "" : "(" + join(args, ", ") + ")") << ".\n";
    }
    out << ":- discontiguous(param/2).\n";
    for (std::size_t i = 0; i < d_.parameters.size(); ++i)
      out << "param(" << quote(d_.parameters[i].name) << ", "
          << prolog_constant(*v_.find_constant(parameter_values_[i].second)) << ").\n";
    return out.str();
  }

  // A clause whose body is user text: the head and any guards go on the text's first line so that
  // Prolog reports the lines of the .rmdp file (messages_ moves the columns of that line back).
  // `construct` names the clause's predicate in messages, e.g. "constraint 'one_place'".
  void add_clause(const std::string& predicate, const std::string& arguments,
                  const std::string& guards, const SourceText& body, const std::string& construct,
                  const SourceLocation& at) {
    const std::string prefix =
        "'" + predicate + "'" + arguments + " :- " + guards + (guards.empty() ? "" : ", ") + "(";
    generated_.push_back({prefix + body.text + "\n).\n", body.start});
    messages_.text(prefix.size(), body.start);
    messages_.name(predicate, construct, at);
  }

  static std::vector<std::string> variables_of(const std::vector<const AtomTemplate*>& atoms,
                                               const std::vector<std::string>& exclude) {
    std::vector<std::string> out;
    for (const AtomTemplate* a : atoms)
      for (const TemplateTerm& t : a->arguments)
        if (t.is_variable &&
            std::find(exclude.begin(), exclude.end(), t.variable) == exclude.end() &&
            std::find(out.begin(), out.end(), t.variable) == out.end())
          out.push_back(t.variable);
    return out;
  }

  void load_program() {
    std::vector<std::string> fluent_indicators;
    for (PredicateId p : d_.fluents())
      fluent_indicators.push_back(v_.predicate(p).name + "/" +
                                  std::to_string(v_.predicate(p).arity()));
    engine_.declare_dynamic(module_, fluent_indicators);

    const SourceText always{"true", d_.location};
    add_clause("$rmdp_goal", "", "", d_.goal ? *d_.goal : always, "the goal",
               d_.goal ? d_.goal->start : d_.location);
    // One predicate per constraint and reward (not one with an index argument): a message about
    // a predicate gives the place of its first clause, which is then the right one.
    for (std::size_t i = 0; i < d_.constraints.size(); ++i)
      add_clause("$rmdp_violated_" + std::to_string(i), "", "", d_.constraints[i].goal,
                 "constraint '" + d_.constraints[i].name + "'", d_.constraints[i].location);
    for (std::size_t i = 0; i < d_.state_rewards.size(); ++i)
      add_clause("$rmdp_reward_" + std::to_string(i), "", "", d_.state_rewards[i].condition,
                 "the condition of the reward at " + where(d_.state_rewards[i].location),
                 d_.state_rewards[i].location);
    for (std::size_t k = 0; k < d_.actions.size(); ++k) {
      const ActionSchema& a = d_.actions[k];
      const model::Predicate& pred = v_.predicate(a.predicate);
      std::vector<std::string> guards;
      for (std::size_t i = 0; i < a.parameters.size(); ++i)
        guards.push_back(quote(v_.type(pred.argument_types[i]).name) + "(" + a.parameters[i] + ")");
      const SourceText pre = a.precondition ? *a.precondition : SourceText{"true", a.location};
      std::string head_args = join(a.parameters, ", ");
      const std::string action = "action '" + pred.name + "'";
      if (a.outcome_generator) {
        // findall keeps repeated solutions (the state query's results are a set): each solution is
        // one outcome, and equal outcomes are merged by adding their probabilities. The outcomes
        // text starts on its own line of the .rmdp file when it can (line ends are added).
        const SourceText& gen = *a.outcome_generator;
        const std::size_t pre_end = pre.start.line + static_cast<std::size_t>(std::count(
                                                         pre.text.begin(), pre.text.end(), '\n'));
        std::string body_text = "(" + pre.text + "\n)";
        const std::string findall = ", findall(o(Prob, Add, Del), (";
        if (pre.start.file == gen.start.file && gen.start.line > pre_end) {
          const std::size_t line_ends = gen.start.line - pre_end - 1;
          body_text += std::string(line_ends, '\n');
          messages_.text(findall.size() + (line_ends == 0 ? 1 : 0), gen.start);
        }
        body_text += findall + gen.text + "\n), Outcomes)";
        const SourceText body{body_text, pre.start};
        add_clause("$rmdp_gen_" + std::to_string(k),
                   "(" + head_args + (head_args.empty() ? "" : ", ") + "Outcomes)",
                   join(guards, ", "), body, "the precondition and outcomes of " + action,
                   a.location);
        derived_goals_.push_back("$rmdp_gen_" + std::to_string(k) + "/" +
                                 std::to_string(a.parameters.size() + 1));
      } else {
        std::vector<const AtomTemplate*> effects;
        for (const OutcomeSchema& o : a.outcomes) {
          for (const AtomTemplate& t : o.add) effects.push_back(&t);
          for (const AtomTemplate& t : o.del) effects.push_back(&t);
        }
        bound_[k] = variables_of(effects, a.parameters);
        std::vector<std::string> all = a.parameters;
        all.insert(all.end(), bound_[k].begin(), bound_[k].end());
        add_clause("$rmdp_act_" + std::to_string(k), all.empty() ? "" : "(" + join(all, ", ") + ")",
                   join(guards, ", "), pre, "the precondition of " + action, a.location);
        derived_goals_.push_back("$rmdp_act_" + std::to_string(k) + "/" +
                                 std::to_string(all.size()));
      }
    }
    if (d_.initial.uniform) {
      const SourceText where =
          d_.initial.where ? *d_.initial.where : SourceText{"true", d_.initial.location};
      std::vector<const AtomTemplate*> atoms;
      for (const AtomTemplate& t : d_.initial.templates) atoms.push_back(&t);
      initial_variables_ = variables_of(atoms, {});
      add_clause(
          "$rmdp_initial",
          "(" + join(initial_variables_, ", ") + (initial_variables_.empty() ? "ok" : "") + ")", "",
          where, "the initial condition", d_.initial.location);
    }

    const std::string facts = facts_text();
    const std::string facts_name = "<" + d_.name + ": types, facts and parameters>";
    std::vector<kb::Source>
        sources;  // views: the texts and names above and in d_ outlive the consult
    sources.push_back({facts, facts_name, 1});
    for (const SourceText& s : d_.knowledge_base) {
      sources.push_back({s.text, s.start.file, static_cast<int>(s.start.line)});
      messages_.text(0, s.start);
    }
    for (const auto& [text, start] : generated_)
      sources.push_back({text, start.file, static_cast<int>(start.line)});
    engine_.consult(module_, sources, limits_);

    std::vector<std::string> derived;
    for (PredicateId p : d_.derived())
      derived.push_back(v_.predicate(p).name + "/" + std::to_string(v_.predicate(p).arity()));
    derived.push_back("$rmdp_goal/0");
    for (std::size_t i = 0; i < d_.constraints.size(); ++i)
      derived.push_back("$rmdp_violated_" + std::to_string(i) + "/0");
    for (std::size_t i = 0; i < d_.state_rewards.size(); ++i)
      derived.push_back("$rmdp_reward_" + std::to_string(i) + "/0");
    derived.insert(derived.end(), derived_goals_.begin(), derived_goals_.end());
    try {
      state_query_.emplace(engine_.state_query(module_, fluent_indicators, derived));
    } catch (const kb::Error& e) {
      if (e.kind() != kb::ErrorKind::usage) throw;
      // A derived predicate without a rule: find it, one predicate at a time.
      for (PredicateId p : d_.derived()) {
        try {
          engine_.state_query(
              module_, fluent_indicators,
              {v_.predicate(p).name + "/" + std::to_string(v_.predicate(p).arity())});
        } catch (const kb::Error&) {
          throw DomainError(d_.declared_at[p], "derived predicate '" + v_.predicate(p).name +
                                                   "' has no rule in the knowledge base "
                                                   "(write its rules in a kb block or file)");
        }
      }
      throw;
    }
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
    for (std::size_t i = 0; i < d_.constraints.size(); ++i)
      violated_symbol_[engine_.symbol("$rmdp_violated_" + std::to_string(i)).handle()] = i;
    for (std::size_t i = 0; i < d_.state_rewards.size(); ++i)
      reward_symbol_[engine_.symbol("$rmdp_reward_" + std::to_string(i)).handle()] = i;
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
  std::string describe(const FluentSet& fluents) const {
    return to_string(model::StateDescription(fluents), *states_);
  }

  // Id of a computed state atom; `what` says where it came from for the error.
  AtomId atom_id(PredicateId p, const std::vector<ConstantId>& args, const SourceLocation& at,
                 const std::string& what) const {
    try {
      return states_->id({p, args});
    } catch (const model::VocabularyError& e) {
      throw DomainError(at, what + " is ill-typed: " + e.what());
    }
  }

  AtomId instantiate(const AtomTemplate& t, const std::map<std::string, ConstantId>& binding,
                     const std::string& action) const {
    std::vector<ConstantId> args;
    for (const TemplateTerm& a : t.arguments) {
      if (!a.is_variable) {
        args.push_back(a.constant);
        continue;
      }
      auto it = binding.find(a.variable);
      if (it == binding.end())
        throw DomainError(t.location, "variable " + a.variable + " of " + action +
                                          " is not bound by the precondition");
      args.push_back(it->second);
    }
    return atom_id(t.predicate, args, t.location, "effect atom of " + action);
  }

  // The fluent set of a computed effect list (kb::Value list of atoms).
  std::vector<AtomId> effect_atoms(const kb::Value& list, const ActionSchema& a,
                                   const std::string& action) const {
    if (list.kind() != kb::Value::Kind::list)
      throw DomainError(
          a.outcome_generator->start,
          "the outcomes of " + action + " must bind Add and Del to lists, got " + list.to_string());
    std::vector<AtomId> out;
    for (const kb::Value& atom : list.args()) {
      auto p = (atom.kind() == kb::Value::Kind::atom || atom.kind() == kb::Value::Kind::compound)
                   ? v_.find_predicate(atom.name())
                   : std::nullopt;
      if (!p || v_.predicate(*p).kind != model::PredicateKind::state ||
          d_.role[*p] != StateRole::fluent)
        throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " name " +
                                                          atom.to_string() +
                                                          ", which is not a fluent atom");
      std::vector<ConstantId> args;
      for (const kb::Value& x : atom.args()) {
        auto c = constant_of(x);
        if (!c)
          throw DomainError(a.outcome_generator->start, "the outcomes of " + action + " hold " +
                                                            atom.to_string() + ": '" +
                                                            x.to_string() + "' is not a constant");
        args.push_back(*c);
      }
      out.push_back(atom_id(*p, args, a.outcome_generator->start,
                            "outcome atom " + atom.to_string() + " of " + action));
    }
    return out;
  }

  std::size_t intern_state(FluentSet fluents) {
    auto [it, fresh] = index_.emplace(std::move(fluents), fluent_sets_.size());
    if (fresh) {
      if (fluent_sets_.size() >= options_.max_states) {
        index_.erase(it);
        fail_at_domain("more than " + std::to_string(options_.max_states) +
                       " reachable states (max_states); the states found need about " +
                       bytes(CompileMemoryModel::estimate(fluent_sets_.size(), atom_count_,
                                                          transition_count_)) +
                       " so far");
      }
      atom_count_ += it->first.size();
      fluent_sets_.push_back(it->first);
      queue_.push_back(it->second);
      descriptions_.emplace_back();
      rewards_.push_back(0.0);
      goals_.push_back(false);
      transitions_.emplace_back();
    }
    return it->second;
  }

  FluentSet apply(const FluentSet& fluents, std::vector<AtomId> add,
                  std::vector<AtomId> del) const {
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
      const model::Atom atom = states_->atom(id);
      kb::GroundAtom g{predicate_symbol_[atom.predicate], {}};
      for (ConstantId c : atom.arguments) g.args.push_back(constant_value_[c]);
      state.push_back(std::move(g));
    }
    try {
      state_query_->evaluate(state, atoms_, terms_, limits_);
    } catch (const kb::Error& e) {
      messages_.rethrow(e, "state " + describe(fluents));
    }

    std::vector<AtomId> description(fluents.begin(), fluents.end());
    bool goal = false;
    double reward = 0.0;
    // Listed outcomes: per ground action the bound variables of its (unique) solution.
    std::map<std::pair<std::size_t, std::vector<ConstantId>>, std::vector<ConstantId>> listed;
    // Violations first: a state that breaks B is reported before anything else about it.
    for (const kb::GroundAtom& g : atoms_)
      if (auto v = violated_symbol_.find(g.predicate.handle()); v != violated_symbol_.end()) {
        const Constraint& c = d_.constraints[v->second];
        throw DomainError(c.location, "integrity constraint '" + c.name +
                                          "' is violated in the reachable state " +
                                          describe(fluents));
      }
    for (const kb::GroundAtom& g : atoms_) {
      const std::uintptr_t h = g.predicate.handle();
      // The user's construct that produced g: a derived predicate or an action's precondition.
      auto construct = [&]() -> std::pair<std::string, SourceLocation> {
        if (auto a = action_symbol_.find(h); a != action_symbol_.end())
          return {"the precondition of action '" +
                      v_.predicate(d_.actions[a->second].predicate).name + "'",
                  d_.actions[a->second].location};
        const PredicateId p = symbol_predicate_.at(h);
        return {"derived predicate '" + v_.predicate(p).name + "'", d_.declared_at[p]};
      };
      auto constants = [&] {
        std::vector<ConstantId> args;
        for (const kb::Constant& c : g.args) {
          auto id = constant_of(c);
          if (!id) {
            const auto [what, at] = construct();
            const std::string value =
                c.is_integer() ? std::to_string(c.as_integer()) : engine_.name(c.symbol());
            throw DomainError(at, what + " gives '" + value +
                                      "', which is not a constant of the domain (in state " +
                                      describe(fluents) + ")");
          }
          args.push_back(*id);
        }
        return args;
      };
      if (h == goal_symbol_) {
        goal = true;
      } else if (auto r = reward_symbol_.find(h); r != reward_symbol_.end()) {
        reward += d_.state_rewards[r->second].value;
      } else if (auto a = action_symbol_.find(h); a != action_symbol_.end()) {
        const std::size_t k = a->second, m = d_.actions[k].parameters.size();
        const std::vector<ConstantId> args = constants();
        std::vector<ConstantId> params(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(m));
        std::vector<ConstantId> bound(args.begin() + static_cast<std::ptrdiff_t>(m), args.end());
        auto [it, fresh] = listed.emplace(std::make_pair(k, params), bound);
        if (!fresh && it->second != bound)
          throw DomainError(d_.actions[k].location,
                            "the precondition of " + action_name(k, params) +
                                " binds its effect variables in two ways in state " +
                                describe(fluents) +
                                ": the effects must be determined by the action");
      } else if (auto p = symbol_predicate_.find(h); p != symbol_predicate_.end()) {
        description.push_back(atom_id(p->second, constants(), d_.declared_at[p->second],
                                      "derived atom " + engine_.to_string(g)));
      }
    }
    std::sort(description.begin(), description.end());
    atom_count_ += description.size() - fluents.size();  // the derived atoms
    descriptions_[s] = model::StateDescription(description);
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
    std::map<std::pair<std::size_t, std::vector<ConstantId>>, std::vector<const kb::Value*>>
        generated;
    for (const kb::Value& t : terms_) {
      const kb::Symbol functor = engine_.symbol(t.name());
      if (auto listed_action = action_symbol_.find(functor.handle());
          listed_action != action_symbol_.end()) {
        // An effect variable left unbound by the precondition.
        const std::size_t k = listed_action->second, m = d_.actions[k].parameters.size();
        for (std::size_t i = m; i < t.args().size(); ++i)
          if (t.args()[i].is_variable())
            throw DomainError(d_.actions[k].location,
                              "variable " + bound_[k][i - m] + " of " +
                                  v_.predicate(d_.actions[k].predicate).name +
                                  " is not bound by the precondition (in state " +
                                  describe(fluents) + ")");
        throw DomainError(d_.actions[k].location, "the precondition of " +
                                                      v_.predicate(d_.actions[k].predicate).name +
                                                      " binds a parameter or effect variable to " +
                                                      t.to_string() + ", not to constants");
      }
      auto it = generator_symbol_.find(functor.handle());
      if (it == generator_symbol_.end()) {
        const auto p = v_.find_predicate(t.name());
        if (!p) throw Error("domain '" + d_.name + "': a derived result is not a flat ground atom");
        throw DomainError(d_.declared_at[*p],
                          "derived predicate '" + t.name() + "' gives " + t.to_string() +
                              ", whose arguments are not all constants of the domain (in state " +
                              describe(fluents) + ")");
      }
      const std::size_t k = it->second, m = d_.actions[k].parameters.size();
      std::vector<ConstantId> params;
      for (std::size_t i = 0; i < m; ++i) {
        auto c = constant_of(t.args()[i]);
        if (!c)
          throw DomainError(d_.actions[k].location,
                            "the precondition of action '" +
                                v_.predicate(d_.actions[k].predicate).name + "' binds parameter " +
                                d_.actions[k].parameters[i] + " to " + t.args()[i].to_string() +
                                ", which is not a constant of the domain");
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
        throw DomainError(
            a.location, "the precondition of " + name +
                            " has several solutions that compute different outcomes in state " +
                            describe(fluents) + ": the outcomes must be determined by the action");
      const AtomId action = actions_->id({a.predicate, params});
      const kb::Value& outcomes = rows.front()->args()[m];
      if (outcomes.kind() != kb::Value::Kind::list || outcomes.args().empty())
        throw DomainError(a.outcome_generator->start,
                          "the outcomes of " + name + " have no solution in state " +
                              describe(fluents) + " although its precondition holds");
      double total = 0.0;
      for (const kb::Value& o : outcomes.args()) {
        const kb::Value& prob = o.args()[0];
        double p = 0.0;
        if (prob.kind() == kb::Value::Kind::integer)
          p = static_cast<double>(prob.as_integer());
        else if (prob.kind() == kb::Value::Kind::floating)
          p = prob.as_floating();
        else
          throw DomainError(
              a.outcome_generator->start,
              "the outcomes of " + name + " bind Prob to " + prob.to_string() + ", not a number");
        if (!(p >= 0.0 && p <= 1.0))
          throw DomainError(a.outcome_generator->start, "the outcomes of " + name +
                                                            " have probability " +
                                                            prob.to_string() + ", not in [0, 1]");
        total += p;
        add_transition(
            s, action,
            apply(fluents, effect_atoms(o.args()[1], a, name), effect_atoms(o.args()[2], a, name)),
            p);
      }
      if (std::abs(total - 1.0) > 1e-9)
        throw DomainError(a.outcome_generator->start, "the outcome probabilities of " + name +
                                                          " sum to " + std::to_string(total) +
                                                          ", expected 1, in state " +
                                                          describe(fluents));
    }
  }

  void add_transition(std::size_t s, AtomId action, FluentSet next, double probability) {
    if (probability == 0.0) return;
    double reward = 0.0;
    for (const ActionReward& r : d_.action_rewards)
      if (actions_->predicate_of(action) == r.action) reward += r.value;
    const std::size_t n = intern_state(std::move(next));
    transitions_[s].push_back({action, n, probability, reward});
    ++transition_count_;
  }

  void initial_states() {
    std::vector<std::pair<FluentSet, double>> initial;
    if (d_.initial.uniform) {
      const std::string goal = "'$rmdp_initial'(" + join(initial_variables_, ", ") +
                               (initial_variables_.empty() ? "ok" : "") + ")";
      const kb::Solutions rows = engine_.query_all(module_, goal, limits_);
      std::set<FluentSet> distinct;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        std::map<std::string, ConstantId> binding;
        for (const std::string& var : initial_variables_) {
          const kb::Value& x = rows.at(r, var);
          auto c = constant_of(x);
          if (!c)
            throw DomainError(d_.initial.location, "the initial condition binds " + var + " to " +
                                                       x.to_string() + ", which is not a constant");
          binding[var] = *c;
        }
        FluentSet set;
        for (const AtomTemplate& t : d_.initial.templates)
          set.push_back(instantiate(t, binding, "the initial distribution"));
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
        distinct.insert(std::move(set));
      }
      for (const FluentSet& set : distinct)
        initial.emplace_back(set, 1.0 / static_cast<double>(distinct.size()));
    } else {
      for (const auto& [p, atoms] : d_.initial.states) {
        FluentSet set;
        for (const AtomTemplate& t : atoms)
          set.push_back(instantiate(t, {}, "the initial distribution"));
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
        initial.emplace_back(std::move(set), p);
      }
    }
    if (initial.empty())
      throw DomainError(
          d_.initial.location,
          "the reachable state space is empty: no state satisfies the initial condition");
    for (auto& [set, p] : initial) {
      const std::size_t s = intern_state(set);
      if (initial_.size() <= s) initial_.resize(s + 1, 0.0);
      initial_[s] += p;
    }
  }

  void explore() {
    try {
      initial_states();
    } catch (const kb::Error& e) {
      messages_.rethrow(e);
    }
    std::size_t expanded = 0;
    auto last_report = std::chrono::steady_clock::now();
    while (!queue_.empty()) {
      const std::size_t s = queue_.front();
      queue_.pop_front();
      expand(s);
      ++expanded;
      if (expanded % 256 != 0) continue;
      const std::uint64_t needed = estimated_bytes(expanded);
      if (options_.memory_budget != 0 && needed > options_.memory_budget)
        fail_at_domain("compiling needs more memory than the budget of " +
                       bytes(options_.memory_budget) + " (memory_budget): after " +
                       std::to_string(expanded) + " of " + std::to_string(fluent_sets_.size()) +
                       " states found, about " + bytes(needed) + " (" + per_state(expanded) + ")");
      const auto now = std::chrono::steady_clock::now();
      if (options_.progress && now - last_report >= options_.progress_interval) {
        last_report = now;
        options_.progress({expanded, fluent_sets_.size(), transition_count_, needed,
                           std::chrono::duration<double>(now - start_).count()});
      }
    }
  }

  void release() {
    index_ = {};
    fluent_sets_ = {};
    queue_ = {};
    descriptions_ = {};
    transitions_ = {};
  }

  // The memory of the search once every state found is expanded: the queued states will add
  // transitions at the average branching of the expanded ones.
  std::uint64_t estimated_bytes(std::size_t expanded) const {
    const double branching =
        expanded ? static_cast<double>(transition_count_) / static_cast<double>(expanded) : 0.0;
    const auto queued_transitions =
        static_cast<std::uint64_t>(branching * static_cast<double>(fluent_sets_.size() - expanded));
    return CompileMemoryModel::estimate(fluent_sets_.size(), atom_count_,
                                        transition_count_ + queued_transitions);
  }

  std::string per_state(std::size_t expanded) const {
    const std::uint64_t states = std::max<std::uint64_t>(1, fluent_sets_.size());
    return bytes(estimated_bytes(expanded) / states) + " per state";
  }

  static std::string bytes(std::uint64_t n) {
    std::ostringstream out;
    out.precision(n >= (std::uint64_t{10} << 30) ? 0 : 1);
    if (n >= (std::uint64_t{1} << 30))
      out << std::fixed << static_cast<double>(n) / static_cast<double>(std::uint64_t{1} << 30)
          << " GiB";
    else if (n >= (std::uint64_t{1} << 20))
      out << std::fixed << static_cast<double>(n) / static_cast<double>(std::uint64_t{1} << 20)
          << " MiB";
    else
      out << n << " bytes";
    return out.str();
  }

  [[noreturn]] void fail_at_domain(const std::string& message) const {
    throw DomainError(d_.location, message);
  }

  // A state that is not a goal needs an allowed action (Section 2); the model would refuse it
  // later, naming only a state number.
  void check_dead_ends() const {
    for (std::size_t s = 0; s < fluent_sets_.size(); ++s)
      if (!goals_[s] && transitions_[s].empty())
        throw DomainError(d_.goal ? d_.goal->start : d_.location,
                          "the reachable state " + describe(fluent_sets_[s]) +
                              " is not a goal, and no action is allowed in it (no precondition "
                              "holds there): make it a goal or "
                              "allow an action in it");
  }

  model::TabularRmdp build() {
    check_dead_ends();
    // Ground actions numbered by their atom id: independent of the search order.
    std::vector<AtomId> action_atoms;
    for (const auto& row : transitions_)
      for (const Transition& t : row) action_atoms.push_back(t.action);
    std::sort(action_atoms.begin(), action_atoms.end());
    action_atoms.erase(std::unique(action_atoms.begin(), action_atoms.end()), action_atoms.end());

    model::TabularRmdpBuilder builder(states_, actions_);
    for (std::size_t s = 0; s < fluent_sets_.size(); ++s)
      builder.add_state(descriptions_[s], rewards_[s], goals_[s]);
    for (AtomId a : action_atoms) builder.add_action(a);
    std::set<std::pair<std::size_t, AtomId>> pairs;
    for (std::size_t s = 0; s < transitions_.size(); ++s)
      for (const Transition& t : transitions_[s]) {
        const auto a = static_cast<ActionId>(
            std::lower_bound(action_atoms.begin(), action_atoms.end(), t.action) -
            action_atoms.begin());
        builder.add_transition(static_cast<StateId>(s), a, static_cast<StateId>(t.next),
                               t.probability, t.reward);
        pairs.emplace(s, t.action);
        ++statistics_.transitions;
      }
    initial_.resize(fluent_sets_.size(), 0.0);
    builder.set_initial(initial_);
    builder.set_discount(d_.discount);
    builder.set_horizon(d_.horizon);
    model::TabularRmdp model = builder.build();
    statistics_.states = model.num_states();
    statistics_.ground_actions = model.num_actions();
    statistics_.pairs = model.num_pairs();
    statistics_.transitions = model.num_transitions();
    return model;
  }

  const Domain& d_;
  const model::Vocabulary& v_;
  CompileOptions options_;
  kb::Engine& engine_;
  kb::QueryOptions limits_;
  std::string module_;
  KbMessages messages_;
  std::vector<std::pair<std::string, std::string>> parameter_values_;
  std::shared_ptr<model::HerbrandBase> states_, actions_;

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
  std::unordered_map<std::uintptr_t, std::size_t> violated_symbol_, reward_symbol_;
  std::uintptr_t goal_symbol_ = 0;

  std::unordered_map<FluentSet, std::size_t, FluentSetHash> index_;
  std::vector<FluentSet> fluent_sets_;
  std::deque<std::size_t> queue_;
  std::vector<model::StateDescription> descriptions_;
  std::vector<double> rewards_;
  std::vector<bool> goals_;
  std::vector<std::vector<Transition>> transitions_;
  std::vector<double> initial_;
  std::vector<kb::GroundAtom> atoms_;
  std::vector<kb::Value> terms_;
  CompileStatistics statistics_;
  std::uint64_t atom_count_ = 0, transition_count_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

std::pair<std::string, std::string> parse_task_flag(const std::string& flag) {
  const auto eq = flag.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == flag.size())
    throw Error("--task " + flag + ": expected name=value (e.g. --task goal=c81)");
  return {flag.substr(0, eq), flag.substr(eq + 1)};
}

CompiledTask compile(const Domain& domain, const TaskAssignment& task,
                     const CompileOptions& options) {
  return Compiler(domain, task, options).run();
}

}  // namespace rmdp::domain
