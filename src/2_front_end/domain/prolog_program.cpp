#include "prolog_program.hpp"

#include <algorithm>
#include <functional>
#include <optional>
#include <sstream>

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

std::vector<std::string> variables_of(const std::vector<const AtomTemplate*>& atoms,
                                      const std::vector<std::string>& exclude) {
  std::vector<std::string> out;
  for (const AtomTemplate* a : atoms)
    for (const TemplateTerm& t : a->arguments)
      if (t.is_variable && std::find(exclude.begin(), exclude.end(), t.variable) == exclude.end() &&
          std::find(out.begin(), out.end(), t.variable) == out.end())
        out.push_back(t.variable);
  return out;
}

std::string arguments_of(const std::vector<std::string>& variables) {
  return "(" + join(variables, ", ") + (variables.empty() ? "ok" : "") + ")";
}

class ProgramWriter {
 public:
  ProgramWriter(kb::Engine& engine, const std::string& module, const Domain& d,
                const std::vector<std::pair<std::string, std::string>>& parameters,
                KbMessages& messages, const kb::QueryOptions& limits)
      : engine_(engine),
        module_(module),
        d_(d),
        v_(*d.vocabulary),
        parameters_(parameters),
        messages_(messages),
        limits_(limits) {}

  LoadedProgram load() {
    std::vector<std::string> fluent_indicators;
    for (PredicateId p : d_.fluents()) fluent_indicators.push_back(indicator(p));
    engine_.declare_thread_local(module_, fluent_indicators);
    add_clauses();
    consult();
    kb::StateQuery query = prepare_state_query(fluent_indicators);
    return LoadedProgram{std::move(query), fluent_indicators, derived_indicators(),
                         std::move(effect_variables_), std::move(initial_variables_)};
  }

 private:
  std::string prolog_constant(ConstantId c) const {
    const std::string& name = v_.constant(c).name;
    return is_integer_name(name) ? std::to_string(std::stoll(name)) : quote(name);
  }

  // Unquoted, as declare_dynamic and state_query take them.
  std::string indicator(PredicateId p) const {
    return v_.predicate(p).name + "/" + std::to_string(v_.predicate(p).arity());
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
    for (std::size_t i = 0; i < d_.parameters.size(); ++i)  // a number or count as a number
      out << "param(" << quote(d_.parameters[i].name) << ", "
          << (d_.parameters[i].kind == Parameter::Kind::constant
                  ? prolog_constant(*v_.find_constant(parameters_[i].second))
                  : parameters_[i].second)
          << ").\n";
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
    clauses_.push_back({prefix + body.text + "\n).\n", body.start});
    messages_.text(prefix.size(), body.start);
    messages_.name(predicate, construct, at);
  }

  void add_clauses() {
    const SourceText always{"true", d_.location};
    add_clause(generated::goal, "", "", d_.goal ? *d_.goal : always, "the goal",
               d_.goal ? d_.goal->start : d_.location);
    for (std::size_t i = 0; i < d_.constraints.size(); ++i)
      add_clause(generated::violated(i), "", "", d_.constraints[i].goal,
                 "constraint '" + d_.constraints[i].name + "'", d_.constraints[i].location);
    for (std::size_t i = 0; i < d_.state_rewards.size(); ++i)
      add_clause(generated::reward(i), "", "", d_.state_rewards[i].condition,
                 "the condition of the reward at " + where(d_.state_rewards[i].location),
                 d_.state_rewards[i].location);
    for (std::size_t k = 0; k < d_.actions.size(); ++k) add_action_clause(k);
    add_when_clauses();
    add_reward_and_terminal_clauses();
    if (d_.initial.uniform) {
      const SourceText where =
          d_.initial.where ? *d_.initial.where : SourceText{"true", d_.initial.location};
      std::vector<const AtomTemplate*> atoms;
      for (const AtomTemplate& t : d_.initial.templates) atoms.push_back(&t);
      initial_variables_ = variables_of(atoms, {});
      add_clause(generated::initial, arguments_of(initial_variables_), "", where,
                 "the initial condition", d_.initial.location);
    }
  }

  // The conditions of action rewards and terminal states, answered by the state query as derived
  // goals: an action reward's answers are the argument tuples its condition holds for.
  void add_reward_and_terminal_clauses() {
    for (std::size_t i = 0; i < d_.action_rewards.size(); ++i) {
      const ActionReward& r = d_.action_rewards[i];
      if (!r.condition) continue;
      const model::Predicate& pred = v_.predicate(r.action);
      std::vector<std::string> head, guards;
      for (std::size_t j = 0; j < r.arguments.size(); ++j) {
        const TemplateTerm& t = r.arguments[j];
        if (!t.is_variable) {
          head.push_back(prolog_constant(t.constant));
          continue;
        }
        // `_` would leave the answer unbound: a fresh variable of the argument's type instead.
        const std::string var = t.variable == "_" ? "_RmdpArg" + std::to_string(j) : t.variable;
        const bool first = std::find(head.begin(), head.end(), var) == head.end();
        head.push_back(var);
        if (first) guards.push_back(quote(v_.type(pred.argument_types[j]).name) + "(" + var + ")");
      }
      add_clause(generated::action_reward(i), head.empty() ? "" : "(" + join(head, ", ") + ")",
                 join(guards, ", "), *r.condition,
                 "the condition of the reward at " + where(r.location), r.location);
      derived_goals_.push_back(generated::action_reward(i) + "/" + std::to_string(head.size()));
    }
    for (std::size_t i = 0; i < d_.terminals.size(); ++i) {
      add_clause(generated::terminal(i), "", "", d_.terminals[i], "the terminal condition",
                 d_.terminals[i].start);
      derived_goals_.push_back(generated::terminal(i) + "/0");
    }
  }

  void add_action_clause(std::size_t k) {
    const ActionSchema& a = d_.actions[k];
    const model::Predicate& pred = v_.predicate(a.predicate);
    std::vector<std::string> guards;
    for (std::size_t i = 0; i < a.parameters.size() && !a.guarded; ++i)
      guards.push_back(quote(v_.type(pred.argument_types[i]).name) + "(" + a.parameters[i] + ")");
    const SourceText pre = a.precondition ? *a.precondition : SourceText{"true", a.location};
    const std::string action = "action '" + pred.name + "'";
    if (a.outcome_generator) {
      const std::string head_args = join(a.parameters, ", ");
      add_clause(generated::computed_action(k),
                 "(" + head_args + (head_args.empty() ? "" : ", ") + "Outcomes)",
                 join(guards, ", "), computed_outcomes_body(pre, *a.outcome_generator),
                 "the precondition and outcomes of " + action, a.location);
      derived_goals_.push_back(generated::computed_action(k) + "/" +
                               std::to_string(a.parameters.size() + 1));
    } else {
      effect_variables_[k] = effect_variables(a);
      std::vector<std::string> all = a.parameters;
      all.insert(all.end(), effect_variables_[k].begin(), effect_variables_[k].end());
      add_clause(generated::listed_action(k), all.empty() ? "" : "(" + join(all, ", ") + ")",
                 join(guards, ", "), pre, "the precondition of " + action, a.location);
      // An action with when conditions is answered by their clause, which calls this one.
      if (!has_conditions(k))
        derived_goals_.push_back(generated::listed_action(k) + "/" + std::to_string(all.size()));
    }
  }

  // The `when` conditions of an action are one clause over the ground actions the action allows
  // (through the action's own clause, once for all its conditions, so that the precondition's
  // other variables stay its own), a disjunct per condition for every binding of its enclosing
  // forall variables: all of them are answered by the one state query. Each condition's text
  // starts on its own line of the .rmdp file when it can (line ends are added).
  void add_when_clauses() {
    const std::vector<WhenEffect> whens = when_effects(d_);
    for (std::size_t first = 0; first < whens.size();) {
      const std::size_t k = whens[first].action;
      std::size_t last = first;
      while (last < whens.size() && whens[last].action == k) ++last;
      add_when_clause(k,
                      std::vector<WhenEffect>(whens.begin() + static_cast<std::ptrdiff_t>(first),
                                              whens.begin() + static_cast<std::ptrdiff_t>(last)));
      first = last;
    }
  }

  bool has_conditions(std::size_t k) const {
    const auto whens = when_effects(d_);
    return std::any_of(whens.begin(), whens.end(),
                       [&](const WhenEffect& w) { return w.action == k; });
  }

  void add_when_clause(std::size_t k, const std::vector<WhenEffect>& whens) {
    const ActionSchema& a = d_.actions[k];
    std::vector<std::string> bound = a.parameters;
    const std::vector<std::string>& effect = effect_variables_.at(k);
    bound.insert(bound.end(), effect.begin(), effect.end());
    std::vector<std::vector<EffectVariable>> forall;
    std::size_t depth = 0;
    for (const WhenEffect& w : whens) {
      forall.push_back(forall_variables_of(w));
      depth = std::max(depth, forall.back().size());
    }
    std::vector<std::string> head = bound;
    head.push_back(generated::when_number);
    for (std::size_t i = 0; i < depth; ++i) head.push_back(forall_slot(i));
    // One disjunct: its number, its forall variables' types, its condition, the head's forall
    // slots (padded with the number).
    const auto opening = [&](std::size_t j) {
      std::string text = generated::when_number + " = " + std::to_string(j);
      for (const EffectVariable& v : forall[j])
        text += ", " + quote(v_.type(v.type).name) + "(" + v.name + ")";
      return text;
    };
    const auto closing = [&](std::size_t j) {
      std::string text = "\n)";
      for (std::size_t i = 0; i < depth; ++i)
        text += ", " + forall_slot(i) + " = " +
                (i < forall[j].size() ? forall[j][i].name : generated::when_number);
      return text;
    };
    // Each disjunct after the first starts on its condition's line when the text so far has not
    // gone past it; `tail` is what the current line holds so far.
    const SourceText& c0 = whens[0].effect->condition;
    std::string body = c0.text + closing(0);
    std::string tail = closing(0).substr(1);
    std::size_t line = c0.start.line +
                       static_cast<std::size_t>(std::count(c0.text.begin(), c0.text.end(), '\n')) +
                       1;
    for (std::size_t j = 1; j < whens.size(); ++j) {
      const SourceText& c = whens[j].effect->condition;
      const std::string lead = " ; " + opening(j) + ", (";
      if (c.start.file == c0.start.file && c.start.line >= line) {
        if (c.start.line > line) tail.clear();
        body += std::string(c.start.line - line, '\n');
        messages_.text(tail.size() + lead.size(), c.start);
        line = c.start.line;
      }
      body += lead + c.text + closing(j);
      tail = closing(j).substr(1);
      line += static_cast<std::size_t>(std::count(c.text.begin(), c.text.end(), '\n')) + 1;
    }
    // The first disjunct, J = -1, answers every ground action allowed, with its effect variables.
    std::string allowed = generated::when_number + " = -1";
    for (std::size_t i = 0; i < depth; ++i)
      allowed += ", " + forall_slot(i) + " = " + generated::when_number;
    const std::string guards = "'" + generated::listed_action(k) + "'" +
                               (bound.empty() ? "" : "(" + join(bound, ", ") + ")") + ", (" +
                               allowed + " ; " + opening(0);
    add_clause(generated::when_condition(k), "(" + join(head, ", ") + ")", guards,
               SourceText{body, c0.start},
               "the condition of a when of action '" + v_.predicate(a.predicate).name + "'",
               whens[0].effect->location);
    derived_goals_.push_back(generated::when_condition(k) + "/" + std::to_string(head.size()));
  }

  static std::string forall_slot(std::size_t i) { return "_RmdpForall" + std::to_string(i); }

  // The typed forall variables around a `when`, outermost first.
  std::vector<EffectVariable> forall_variables_of(const WhenEffect& when) const {
    std::vector<EffectVariable> out;
    const std::function<bool(const std::vector<EffectSchema>&)> find =
        [&](const std::vector<EffectSchema>& block) {
          for (const EffectSchema& e : block) {
            if (&e == when.effect) return true;
            const std::size_t outer = out.size();
            out.insert(out.end(), e.variables.begin(), e.variables.end());
            if (find(e.effects)) return true;
            for (const EffectBranch& b : e.branches)
              if (find(b.effects)) return true;
            out.resize(outer);
          }
          return false;
        };
    for (const OutcomeSchema& o : d_.actions[when.action].outcomes)
      if (find(o.effects)) break;
    return out;
  }

  // findall keeps repeated solutions (the state query's results are a set): each solution is one
  // outcome, and equal outcomes are merged by adding their probabilities. The outcomes text starts
  // on its own line of the .rmdp file when it can (line ends are added).
  SourceText computed_outcomes_body(const SourceText& pre, const SourceText& gen) {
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
    return SourceText{body_text, pre.start};
  }

  void consult() {
    const std::string facts = facts_text();
    const std::string facts_name = "<" + d_.name + ": types, facts and parameters>";
    std::vector<kb::Source> sources;  // views: the texts and names above and in d_ outlive it
    sources.push_back({facts, facts_name, 1});
    for (const SourceText& s : d_.knowledge_base) {
      sources.push_back({s.text, s.start.file, static_cast<int>(s.start.line)});
      messages_.text(0, s.start);
    }
    for (const auto& [text, start] : clauses_)
      sources.push_back({text, start.file, static_cast<int>(start.line)});
    engine_.consult(module_, sources, limits_);
  }

  std::vector<std::string> derived_indicators() const {
    std::vector<std::string> derived;
    for (PredicateId p : d_.derived()) derived.push_back(indicator(p));
    derived.push_back(generated::goal + "/0");
    for (std::size_t i = 0; i < d_.constraints.size(); ++i)
      derived.push_back(generated::violated(i) + "/0");
    for (std::size_t i = 0; i < d_.state_rewards.size(); ++i)
      derived.push_back(generated::reward(i) + "/0");
    derived.insert(derived.end(), derived_goals_.begin(), derived_goals_.end());
    return derived;
  }

  kb::StateQuery prepare_state_query(const std::vector<std::string>& fluent_indicators) {
    try {
      return engine_.state_query(module_, fluent_indicators, derived_indicators());
    } catch (const kb::Error& e) {
      if (e.kind() != kb::ErrorKind::usage) throw;
      // A derived predicate without a rule: find it, one predicate at a time.
      for (PredicateId p : d_.derived()) {
        try {
          engine_.state_query(module_, fluent_indicators, {indicator(p)});
        } catch (const kb::Error&) {
          throw DomainError(d_.declared_at[p], "derived predicate '" + v_.predicate(p).name +
                                                   "' has no rule in the knowledge base "
                                                   "(write its rules in a kb block or file)");
        }
      }
      throw;
    }
  }

  kb::Engine& engine_;
  const std::string& module_;
  const Domain& d_;
  const model::Vocabulary& v_;
  const std::vector<std::pair<std::string, std::string>>& parameters_;
  KbMessages& messages_;
  const kb::QueryOptions& limits_;

  std::vector<std::pair<std::string, SourceLocation>> clauses_;
  std::vector<std::string> derived_goals_;
  std::map<std::size_t, std::vector<std::string>> effect_variables_;
  std::vector<std::string> initial_variables_;
};

}  // namespace

namespace {

void collect_whens(std::size_t k, const std::vector<EffectSchema>& block,
                   std::vector<std::string>& forall, std::vector<WhenEffect>& out) {
  for (const EffectSchema& e : block) {
    if (e.kind == EffectSchema::Kind::when) out.push_back({k, &e, forall});
    const std::size_t outer = forall.size();
    for (const EffectVariable& v : e.variables) forall.push_back(v.name);
    collect_whens(k, e.effects, forall, out);
    for (const EffectBranch& b : e.branches) collect_whens(k, b.effects, forall, out);
    forall.resize(outer);
  }
}

void collect_variables(const std::vector<EffectSchema>& block, std::vector<std::string>& bound,
                       std::vector<std::string>& out) {
  for (const EffectSchema& e : block) {
    for (const AtomTemplate& t : e.atoms)
      for (const TemplateTerm& term : t.arguments)
        if (term.is_variable &&
            std::find(bound.begin(), bound.end(), term.variable) == bound.end() &&
            std::find(out.begin(), out.end(), term.variable) == out.end())
          out.push_back(term.variable);
    const std::size_t outer = bound.size();
    for (const EffectVariable& v : e.variables) bound.push_back(v.name);
    collect_variables(e.effects, bound, out);
    for (const EffectBranch& b : e.branches) collect_variables(b.effects, bound, out);
    bound.resize(outer);
  }
}

}  // namespace

std::vector<WhenEffect> when_effects(const Domain& domain) {
  std::vector<WhenEffect> out;
  for (std::size_t k = 0; k < domain.actions.size(); ++k) {
    std::vector<std::string> forall;
    for (const OutcomeSchema& o : domain.actions[k].outcomes)
      collect_whens(k, o.effects, forall, out);
  }
  return out;
}

std::vector<std::string> effect_variables(const ActionSchema& a) {
  std::vector<const AtomTemplate*> atoms;
  for (const OutcomeSchema& o : a.outcomes) {
    for (const AtomTemplate& t : o.add) atoms.push_back(&t);
    for (const AtomTemplate& t : o.del) atoms.push_back(&t);
  }
  std::vector<std::string> out = variables_of(atoms, a.parameters);
  for (const OutcomeSchema& o : a.outcomes) {
    std::vector<std::string> bound = a.parameters;
    bound.insert(bound.end(), out.begin(), out.end());
    std::vector<std::string> nested;
    collect_variables(o.effects, bound, nested);
    out.insert(out.end(), nested.begin(), nested.end());
  }
  return out;
}

kb::StateQuery LoadedProgram::make_state_query(kb::Engine& engine,
                                               const std::string& module) const {
  return engine.state_query(module, fluents, derived);
}

std::string LoadedProgram::initial_goal() const {
  return "'" + generated::initial + "'" + arguments_of(initial_variables);
}

LoadedProgram load_program(kb::Engine& engine, const std::string& module, const Domain& domain,
                           const std::vector<std::pair<std::string, std::string>>& parameters,
                           KbMessages& messages, const kb::QueryOptions& limits) {
  return ProgramWriter(engine, module, domain, parameters, messages, limits).load();
}

std::string where(const SourceLocation& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
}

std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

bool is_integer_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace rmdp::domain
