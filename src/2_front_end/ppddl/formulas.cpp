// Lowered names, variable scopes, and PPDDL formulas as Prolog text.

#include <algorithm>
#include <string>
#include <vector>

#include "detail/lowering.hpp"

namespace rmdp::ppddl::detail {

namespace {

std::string where(const SourceLocation& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column);
}

/// A constant as an operand of '==': in parentheses, since a name such as `table` or `dynamic`
/// is a Prolog prefix operator that would otherwise take the rest of the goal as its operand.
std::string operand(const Term& t, const std::string& text) {
  return t.variable ? text : "(" + text + ")";
}

std::string term_text(const Term& t, Names& names, const Scope& scope) {
  if (!t.variable) return names.object(t.name);
  const std::string* v = scope.find(t.name.key);
  if (!v) names.fail(t.name.location, "unknown variable '?" + t.name.spelling + "'");
  return *v;
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

/// The conjuncts of a formula, through nested conjunctions, in order.
void conjuncts(const Formula& f, std::vector<const Formula*>& out) {
  if (f.kind != Formula::Kind::conjunction) {
    out.push_back(&f);
    return;
  }
  for (const Formula& c : f.children) conjuncts(c, out);
}

bool names_variable(const Atom& a, const std::string& variable, const Scope& scope) {
  return std::any_of(a.arguments.begin(), a.arguments.end(), [&](const Term& t) {
    const std::string* v = t.variable ? scope.find(t.name.key) : nullptr;
    return v && *v == variable;
  });
}

}  // namespace

std::string dsl_name(const std::string& key) {
  std::string out = key;
  std::replace(out.begin(), out.end(), '-', '_');
  return out;
}

std::string Names::claim(const Name& name, const std::string& what) {
  const std::string lowered = dsl_name(name.key);
  auto [it, fresh] =
      claimed_.emplace(lowered, std::make_pair(what + " '" + name.spelling + "'", name.location));
  if (!fresh)
    fail(name.location, "the " + what + " '" + name.spelling + "' lowers to the DSL name '" +
                            lowered + "' of the " + it->second.first + " at " +
                            where(it->second.second) +
                            " (the DSL has one name space for types, predicates, actions and "
                            "objects)");
  return lowered;
}

std::string Names::fresh(const std::string& base, const SourceLocation& at,
                         const std::string& what) {
  std::string name = base;
  for (int i = 2; claimed_.contains(name); ++i) name = base + "_" + std::to_string(i);
  claimed_.emplace(name, std::make_pair(what, at));
  return name;
}

std::string Names::type(const TypeRef& t) {
  if (t.members.empty()) return "object";
  std::vector<std::string> members;
  for (const Name& m : t.members) {
    auto it = types.find(m.key);
    if (it == types.end()) fail(m.location, "unknown type '" + m.spelling + "'");
    if (std::find(members.begin(), members.end(), it->second) == members.end())
      members.push_back(it->second);
  }
  // A union with object is object (which has no supertype to give).
  if (members.size() == 1 || std::find(members.begin(), members.end(), "object") != members.end())
    return members.size() == 1 ? members.front() : "object";
  std::sort(members.begin(), members.end());
  auto found = unions.find(members);
  if (found != unions.end()) return found->second;
  const std::string name =
      fresh("either_" + join(members, "_"), t.location, "union type (either ...)");
  unions.emplace(members, name);
  type_order.emplace_back(name, t.location);
  supertypes[name] = {"object"};
  for (const std::string& m : members) supertypes[m].push_back(name);
  return name;
}

const Names::Predicate& Names::predicate(const Atom& atom) const {
  auto it = predicates.find(atom.predicate.key);
  if (it == predicates.end())
    fail(atom.predicate.location, "unknown predicate '" + atom.predicate.spelling + "'");
  const std::size_t arity = it->second.argument_types.size();
  if (arity != atom.arguments.size())
    fail(atom.predicate.location, "wrong arity: '" + atom.predicate.spelling + "' takes " +
                                      std::to_string(arity) + " argument" +
                                      (arity == 1 ? "" : "s") + ", given " +
                                      std::to_string(atom.arguments.size()));
  return it->second;
}

const std::string& Names::object(const Name& name) const {
  auto it = objects.find(name.key);
  if (it == objects.end()) fail(name.location, "unknown object '" + name.spelling + "'");
  return it->second;
}

std::string Scope::bind(const Name& variable) {
  const std::string base = "X_" + dsl_name(variable.key);
  std::string name = base;
  for (int i = 2; used_.contains(name); ++i) name = base + "_" + std::to_string(i);
  used_.insert(name);
  bound_.emplace_back(variable.key, name);
  return name;
}

const std::string* Scope::find(const std::string& key) const {
  for (auto it = bound_.rbegin(); it != bound_.rend(); ++it)
    if (it->first == key) return &it->second;
  return nullptr;
}

std::string type_guard(const std::string& type, const std::string& variable) {
  return type + "(" + variable + ")";
}

std::string guarded(const std::vector<Guard>& guards, const Formula* f, Names& names,
                    Scope& scope) {
  std::vector<const Formula*> goals;
  if (f) conjuncts(*f, goals);
  std::vector<const Guard*> pending;
  for (const Guard& g : guards) pending.push_back(&g);
  std::vector<std::string> parts;
  const auto place = [&](const Atom* after) {
    std::erase_if(pending, [&](const Guard* g) {
      if (after && !names_variable(*after, g->variable, scope)) return false;
      parts.push_back(g->goal);
      return true;
    });
  };
  for (const Formula* g : goals) {
    if (g->kind != Formula::Kind::atom) place(nullptr);
    parts.push_back(prolog(*g, names, scope));
    if (g->kind == Formula::Kind::atom) place(&g->atom);
  }
  place(nullptr);
  if (parts.empty()) return "true";
  return parts.size() == 1 ? parts.front() : "(" + join(parts, ", ") + ")";
}

std::string prolog(const Atom& a, Names& names, const Scope& scope) {
  const Names::Predicate& p = names.predicate(a);
  if (a.arguments.empty()) return p.name;
  std::vector<std::string> args;
  for (const Term& t : a.arguments) args.push_back(term_text(t, names, scope));
  return p.name + "(" + join(args, ", ") + ")";
}

std::string prolog(const Formula& f, Names& names, Scope& scope) {
  using Kind = Formula::Kind;
  switch (f.kind) {
    case Kind::atom:
      return prolog(f.atom, names, scope);
    case Kind::equal: {
      const std::string a = term_text(f.terms[0], names, scope);
      const std::string b = term_text(f.terms[1], names, scope);
      return operand(f.terms[0], a) + " == " + operand(f.terms[1], b);
    }
    case Kind::conjunction:
    case Kind::disjunction: {
      if (f.children.empty()) return f.kind == Kind::conjunction ? "true" : "fail";
      std::vector<std::string> parts;
      for (const Formula& c : f.children) parts.push_back(prolog(c, names, scope));
      if (parts.size() == 1) return parts.front();
      return "(" + join(parts, f.kind == Kind::conjunction ? ", " : " ; ") + ")";
    }
    case Kind::negation:
      return "\\+ (" + prolog(f.children[0], names, scope) + ")";
    case Kind::implication:
      return "(\\+ (" + prolog(f.children[0], names, scope) + ") ; " +
             prolog(f.children[1], names, scope) + ")";
    case Kind::exists:
    case Kind::forall: {
      std::vector<Guard> guards;
      for (const Typed& v : f.variables) {
        const std::string type = names.type(v.type);
        const std::string variable = scope.bind(v.name);
        guards.push_back({variable, type_guard(type, variable)});
      }
      if (guards.empty() || f.kind == Kind::exists) {
        // Existence only: the guards go after the leading atoms that bind their variables.
        const std::string body = guarded(guards, &f.children[0], names, scope);
        scope.pop(f.variables.size());
        return body;
      }
      const std::string body = prolog(f.children[0], names, scope);
      scope.pop(f.variables.size());
      std::vector<std::string> goals;
      for (const Guard& g : guards) goals.push_back(g.goal);
      const std::string generator =
          goals.size() == 1 ? goals.front() : "(" + join(goals, ", ") + ")";
      return "forall(" + generator + ", " + body + ")";
    }
  }
  return "true";
}

dsl::ast::Atom dsl_atom(const Atom& a, Names& names, const Scope& scope) {
  const Names::Predicate& p = names.predicate(a);
  dsl::ast::Atom out{a.location, {p.name, a.predicate.location}, {}};
  for (const Term& t : a.arguments) {
    const auto kind = t.variable ? dsl::ast::Term::Kind::variable : dsl::ast::Term::Kind::constant;
    out.arguments.push_back({kind, term_text(t, names, scope), t.name.location});
  }
  return out;
}

}  // namespace rmdp::ppddl::detail
