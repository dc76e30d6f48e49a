#include "rmdp/3_abstraction/abstraction/abstract_state.hpp"

#include <map>
#include <stdexcept>

#include "canonical.hpp"
#include "core.hpp"
#include "homomorphism.hpp"
#include "pattern.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"

namespace rmdp::abstraction {
namespace {

// The most specific of `types` when they form a chain (they do for well-typed atoms); nullopt
// otherwise.
std::optional<TypeId> most_specific(const std::vector<TypeId>& types, const model::Vocabulary& v) {
  if (types.empty()) return std::nullopt;
  TypeId best = types.front();
  for (TypeId t : types) {
    if (v.is_subtype(t, best))
      best = t;
    else if (!v.is_subtype(best, t))
      return std::nullopt;
  }
  return best;
}

void check_well_formed(const AbstractState& s, const model::Vocabulary& v) {
  for (const AbstractAtom& a : s.atoms) {
    if (a.predicate >= v.num_predicates())
      throw std::invalid_argument("abstract atom with unknown predicate id " +
                                  std::to_string(a.predicate));
    if (a.arguments.size() != v.predicate(a.predicate).arity())
      throw std::invalid_argument("abstract atom of '" + v.predicate(a.predicate).name + "' with " +
                                  std::to_string(a.arguments.size()) + " arguments");
    for (const Term& t : a.arguments) {
      if (t.is_variable && t.index >= s.variable_types.size())
        throw std::invalid_argument("abstract atom with an unknown variable");
      if (!t.is_variable && t.index >= v.num_constants())
        throw std::invalid_argument("abstract atom with unknown constant id");
    }
  }
}

std::string print_atom(PredicateId p, const std::vector<Term>& args, const model::Vocabulary& v,
                       const std::vector<TypeId>* annotate, std::vector<bool>* printed) {
  std::string out = v.predicate(p).name;
  if (args.empty()) return out;
  out += '(';
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i) out += ", ";
    const Term& t = args[i];
    if (!t.is_variable) {
      out += v.constant(t.index).name;
      continue;
    }
    out += variable_name(t.index);
    if (annotate && !(*printed)[t.index]) {
      (*printed)[t.index] = true;
      const TypeId type = (*annotate)[t.index];
      if (type != TypeId(-1)) out += ":" + v.type(type).name;
    }
  }
  out += ')';
  return out;
}

// --- parsing -----------------------------------------------------------------------------------

struct Lexer {
  std::string_view text, what;
  std::size_t at = 0;

  [[noreturn]] void fail(const std::string& message) const {
    // Columns count characters (UTF-8 code points), not bytes: `∧` is one column.
    std::size_t column = 1;
    for (std::size_t i = 0; i < at && i < text.size(); ++i)
      column += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
    throw AbstractionError(std::string(what) + " '" + std::string(text) + "': " + message +
                           " at column " + std::to_string(column));
  }
  void skip() {
    while (at < text.size() &&
           (text[at] == ' ' || text[at] == '\t' || text[at] == '\n' || text[at] == '\r'))
      ++at;
  }
  bool done() {
    skip();
    return at >= text.size();
  }
  bool eat(std::string_view token) {
    skip();
    if (text.substr(at, token.size()) == token) {
      at += token.size();
      return true;
    }
    return false;
  }
  std::string identifier() {
    skip();
    const std::size_t start = at;
    auto ok = [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-' || c == '\'' || c == '.';
    };
    while (at < text.size() && ok(text[at])) ++at;
    if (at == start) fail("expected a name");
    return std::string(text.substr(start, at - start));
  }
};

bool is_variable_name(const std::string& name) {
  return (name[0] >= 'A' && name[0] <= 'Z') || name[0] == '_';
}

struct ParsedAtom {
  PredicateId predicate;
  std::vector<std::string> terms;
  std::vector<std::string> annotations;  // per term, "" when none
};

std::vector<ParsedAtom> parse_atoms(Lexer& lx, const model::Vocabulary& v,
                                    model::PredicateKind kind, bool allow_many) {
  std::vector<ParsedAtom> atoms;
  if (lx.eat("⊤")) {
    if (!lx.done()) lx.fail("unexpected text after the empty conjunction");
    return atoms;
  }
  for (;;) {
    ParsedAtom a;
    const std::size_t name_at = (lx.skip(), lx.at);
    const std::string name = lx.identifier();
    const auto p = v.find_predicate(name);
    if (!p) {
      lx.at = name_at;
      lx.fail("unknown predicate '" + name + "'");
    }
    if (v.predicate(*p).kind != kind) {
      lx.at = name_at;
      lx.fail("'" + name + "' is " +
              (kind == model::PredicateKind::state
                   ? "an action predicate, expected a state predicate"
                   : "a state predicate, expected an action predicate"));
    }
    a.predicate = *p;
    if (lx.eat("(")) {
      do {
        a.terms.push_back(lx.identifier());
        a.annotations.push_back(lx.eat(":") ? lx.identifier() : std::string());
      } while (lx.eat(","));
      if (!lx.eat(")")) lx.fail("expected ',' or ')'");
    }
    if (a.terms.size() != v.predicate(*p).arity()) {
      lx.at = name_at;
      lx.fail("'" + name + "' has arity " + std::to_string(v.predicate(*p).arity()) + ", given " +
              std::to_string(a.terms.size()) + " arguments");
    }
    atoms.push_back(std::move(a));
    if (lx.done()) break;
    if (!allow_many) lx.fail("unexpected text after the action");
    if (!(lx.eat("∧") || lx.eat("&") || lx.eat("/\\"))) lx.fail("expected '∧' between atoms");
  }
  return atoms;
}

}  // namespace

std::string variable_name(std::size_t i) {
  static const char* first[] = {"X", "Y", "Z", "W", "V", "U"};
  if (i < 6) return first[i];
  return "X" + std::to_string(i - 5);
}

std::string to_string(const AbstractState& s, const model::Vocabulary& v) {
  check_well_formed(s, v);
  if (s.atoms.empty()) return "⊤";
  // A variable's type is printed when the positions it occupies do not imply it.
  const std::size_t k = s.num_variables();
  std::vector<std::vector<TypeId>> declared(k);
  for (const AbstractAtom& a : s.atoms)
    for (std::size_t i = 0; i < a.arguments.size(); ++i)
      if (a.arguments[i].is_variable)
        declared[a.arguments[i].index].push_back(v.predicate(a.predicate).argument_types[i]);
  std::vector<TypeId> annotate(k, TypeId(-1));
  for (std::size_t x = 0; x < k; ++x) {
    const auto implied = most_specific(declared[x], v);
    if (!implied || *implied != s.variable_types[x]) annotate[x] = s.variable_types[x];
  }
  std::vector<bool> printed(k, false);
  std::string out;
  for (const AbstractAtom& a : s.atoms) {
    if (!out.empty()) out += " ∧ ";
    out += print_atom(a.predicate, a.arguments, v, &annotate, &printed);
  }
  return out;
}

std::string to_string(const AbstractAction& a, const model::Vocabulary& v) {
  if (a.predicate >= v.num_predicates() || a.arguments.size() != v.predicate(a.predicate).arity())
    throw std::invalid_argument("ill-formed abstract action");
  return print_atom(a.predicate, a.arguments, v, nullptr, nullptr);
}

AbstractState parse_abstract_state(std::string_view text, const model::Vocabulary& v) {
  Lexer lx{text, "abstract state"};
  if (lx.done()) lx.fail("empty text (the empty conjunction is written ⊤)");
  const std::vector<ParsedAtom> atoms = parse_atoms(lx, v, model::PredicateKind::state, true);
  AbstractState s;
  std::map<std::string, std::uint32_t> index;
  std::vector<std::vector<TypeId>> declared;
  std::vector<std::string> annotation;
  for (const ParsedAtom& pa : atoms) {
    AbstractAtom a;
    a.predicate = pa.predicate;
    const model::Predicate& pred = v.predicate(pa.predicate);
    for (std::size_t i = 0; i < pa.terms.size(); ++i) {
      const std::string& name = pa.terms[i];
      if (is_variable_name(name)) {
        auto [it, fresh] = index.emplace(name, static_cast<std::uint32_t>(declared.size()));
        if (fresh) {
          declared.emplace_back();
          annotation.emplace_back();
        }
        declared[it->second].push_back(pred.argument_types[i]);
        if (!pa.annotations[i].empty()) {
          if (!annotation[it->second].empty() && annotation[it->second] != pa.annotations[i])
            lx.fail("variable " + name + " is given two types, '" + annotation[it->second] +
                    "' and '" + pa.annotations[i] + "'");
          annotation[it->second] = pa.annotations[i];
        }
        a.arguments.push_back(Term::variable(it->second));
      } else {
        if (!pa.annotations[i].empty()) lx.fail("the constant '" + name + "' cannot carry a type");
        const auto c = v.find_constant(name);
        if (!c) lx.fail("unknown constant '" + name + "'");
        if (!v.is_subtype(v.constant(*c).type, pred.argument_types[i]))
          lx.fail("argument " + std::to_string(i + 1) + " of '" + pred.name +
                  "' must be of type '" + v.type(pred.argument_types[i]).name + "', but '" + name +
                  "' is of type '" + v.type(v.constant(*c).type).name + "'");
        a.arguments.push_back(Term::constant(*c));
      }
    }
    s.atoms.push_back(std::move(a));
  }
  std::vector<std::string> names(declared.size());
  for (const auto& [name, i] : index) names[i] = name;
  for (std::size_t x = 0; x < declared.size(); ++x) {
    TypeId type;
    if (!annotation[x].empty()) {
      const auto t = v.find_type(annotation[x]);
      if (!t) lx.fail("unknown type '" + annotation[x] + "' of variable " + names[x]);
      for (TypeId d : declared[x])
        if (!v.is_subtype(*t, d))
          lx.fail("variable " + names[x] + " of type '" + annotation[x] + "' stands where a '" +
                  v.type(d).name + "' is expected");
      type = *t;
    } else {
      const auto implied = most_specific(declared[x], v);
      if (!implied) lx.fail("variable " + names[x] + " stands at positions of unrelated types");
      type = *implied;
    }
    s.variable_types.push_back(type);
  }
  return s;
}

AbstractAction parse_abstract_action(std::string_view text, const model::Vocabulary& v) {
  Lexer lx{text, "abstract action"};
  if (lx.done()) lx.fail("empty text");
  const std::vector<ParsedAtom> atoms = parse_atoms(lx, v, model::PredicateKind::action, false);
  if (atoms.size() != 1) lx.fail("expected one action atom");
  const ParsedAtom& pa = atoms.front();
  const model::Predicate& pred = v.predicate(pa.predicate);
  AbstractAction a;
  a.predicate = pa.predicate;
  std::map<std::string, int> seen;
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < pa.terms.size(); ++i) {
    const std::string& name = pa.terms[i];
    if (!pa.annotations[i].empty()) lx.fail("the arguments of an abstract action carry no types");
    if (is_variable_name(name)) {
      if (seen[name]++)
        lx.fail("variable " + name + " is repeated; abstract actions have fresh variables");
      a.arguments.push_back(Term::variable(next++));
    } else {
      const auto c = v.find_constant(name);
      if (!c) lx.fail("unknown constant '" + name + "'");
      if (!v.is_subtype(v.constant(*c).type, pred.argument_types[i]))
        lx.fail("argument " + std::to_string(i + 1) + " of '" + pred.name + "' must be of type '" +
                v.type(pred.argument_types[i]).name + "'");
      a.arguments.push_back(Term::constant(*c));
    }
  }
  return a;
}

AbstractState canonical_form(const AbstractState& state, const model::Vocabulary& vocabulary) {
  check_well_formed(state, vocabulary);
  detail::Canonicalizer c(vocabulary);
  detail::Pattern out;
  std::vector<std::uint32_t> key;
  c.canonicalize(detail::to_pattern(state), out, key);
  return detail::to_state(out);
}

AbstractState core_of(const AbstractState& state, const model::Vocabulary& vocabulary) {
  check_well_formed(state, vocabulary);
  detail::CoreReducer cores(vocabulary);
  detail::Canonicalizer c(vocabulary);
  detail::Pattern reduced, out;
  std::vector<std::uint32_t> key;
  cores.reduce(detail::to_pattern(state), reduced);
  c.canonicalize(reduced, out, key);
  return detail::to_state(out);
}

bool are_variants(const AbstractState& a, const AbstractState& b,
                  const model::Vocabulary& vocabulary) {
  return canonical_form(a, vocabulary) == canonical_form(b, vocabulary);
}

std::optional<std::vector<Term>> find_homomorphism(const AbstractState& from,
                                                   const AbstractState& to,
                                                   const model::Vocabulary& vocabulary) {
  check_well_formed(from, vocabulary);
  check_well_formed(to, vocabulary);
  std::vector<std::uint32_t> map;
  if (!detail::find_homomorphism(detail::to_pattern(from), detail::to_pattern(to), {}, map,
                                 vocabulary))
    return std::nullopt;
  std::vector<Term> out;
  for (std::uint32_t t : map)
    out.push_back(detail::is_var(t) ? Term::variable(detail::var_index(t)) : Term::constant(t));
  return out;
}

}  // namespace rmdp::abstraction
