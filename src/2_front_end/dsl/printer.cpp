#include "rmdp/2_front_end/dsl/printer.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rmdp::dsl {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string where(const ast::SourceLocation& l) {
  if (l.file.empty()) return "";
  return " (at " + l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.column) + ")";
}

class Printer {
 public:
  std::string run(const ast::File& file) {
    bool first = true;
    for (const ast::Item& item : file.items) {
      // A blank line around multi-line items keeps the text readable.
      const bool block = std::holds_alternative<ast::Action>(item) ||
                         std::holds_alternative<ast::Constants>(item) ||
                         std::holds_alternative<ast::Facts>(item) ||
                         std::holds_alternative<ast::KnowledgeBase>(item) ||
                         std::holds_alternative<ast::Initial>(item);
      if (!first && (block || last_was_block_)) out_ += '\n';
      first = false;
      last_was_block_ = block;
      std::visit([this](const auto& node) { this->item(node); }, item);
    }
    return std::move(out_);
  }

 private:
  std::string out_;
  bool last_was_block_ = false;

  void indent(int depth) { out_.append(static_cast<std::size_t>(2 * depth), ' '); }

  static std::string number(const ast::Number& n) {
    if (!n.spelling.empty()) return n.spelling;
    if (!std::isfinite(n.value))
      throw Error("cannot write the number " + std::to_string(n.value) + " in the DSL" +
                  where(n.location));
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, n.value);
    // Shortest round-trip form: "0.25", "1e-05", "-3", all of which the grammar reads.
    return std::string(buffer, end);
  }

  void prolog(const ast::SourceText& text) {
    if (text.text.find("|}") != std::string::npos)
      throw Error("cannot write Prolog text holding '|}' in a {| |} block" + where(text.start));
    out_ += "{|";
    out_ += text.text;
    out_ += "|}";
  }

  void string_literal(const std::string& s) {
    out_ += '"';
    for (char c : s) {
      if (c == '\n' || c == '\r') throw Error("cannot write a path holding an end of line: " + s);
      if (c == '"' || c == '\\') out_ += '\\';
      out_ += c;
    }
    out_ += '"';
  }

  template <class T, class F>
  void list(const std::vector<T>& xs, F&& each) {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (i > 0) out_ += ", ";
      each(xs[i]);
    }
  }

  void atom(const ast::Atom& a) {
    out_ += a.predicate.name;
    if (a.arguments.empty()) return;
    out_ += '(';
    list(a.arguments, [this](const ast::Term& t) { out_ += t.text; });
    out_ += ')';
  }

  void ground_atom(const ast::GroundAtom& a) {
    out_ += a.predicate.name;
    if (a.arguments.empty()) return;
    out_ += '(';
    list(a.arguments, [this](const ast::Identifier& c) { out_ += c.name; });
    out_ += ')';
  }

  void atoms(const std::vector<ast::Atom>& xs) {
    list(xs, [this](const ast::Atom& a) { atom(a); });
  }

  void params(const std::vector<ast::ActionParam>& ps) {
    list(ps, [this](const ast::ActionParam& p) { out_ += p.variable.name + " : " + p.type.name; });
  }

  void atom_line(int depth, const char* keyword, const std::vector<ast::Atom>& xs) {
    if (xs.empty()) return;
    indent(depth);
    out_ += keyword;
    out_ += ' ';
    atoms(xs);
    out_ += ";\n";
  }

  void effects(int depth, const std::vector<ast::Effect>& es) {
    for (const ast::Effect& e : es) effect(depth, e);
  }

  // `{ ... }` of a nested block, opened on the current line.
  void block(int depth, const std::vector<ast::Effect>& es) {
    out_ += "{\n";
    effects(depth + 1, es);
    indent(depth);
    out_ += "}\n";
  }

  void effect(int depth, const ast::Effect& e) {
    std::visit(
        Overloaded{
            [&](const ast::AddEffect& x) { atom_line(depth, "add", x.atoms); },
            [&](const ast::DelEffect& x) { atom_line(depth, "del", x.atoms); },
            [&](const ast::RewardEffect& x) {
              indent(depth);
              out_ += "reward " + number(x.value) + ";\n";
            },
            [&](const ast::WhenEffect& x) {
              indent(depth);
              out_ += "when ";
              prolog(x.condition);
              out_ += ' ';
              block(depth, x.effects);
            },
            [&](const ast::ForallEffect& x) {
              if (x.variables.empty())
                throw Error("cannot write a forall effect without variables" + where(x.location));
              indent(depth);
              out_ += "forall (";
              params(x.variables);
              out_ += ") ";
              block(depth, x.effects);
            },
            [&](const ast::ProbabilisticEffect& x) {
              if (x.branches.empty())
                throw Error("cannot write a probabilistic effect without branches" +
                            where(x.location));
              indent(depth);
              out_ += "probabilistic {\n";
              for (const ast::ProbabilisticBranch& b : x.branches) {
                indent(depth + 1);
                out_ += number(b.probability) + ' ';
                block(depth + 1, b.effects);
              }
              indent(depth);
              out_ += "}\n";
            },
        },
        e.node);
  }

  // A range's last bound: a constant, or `prefix{n}` naming a count task parameter n where the
  // tree has such bounds (the prefix is the first bound's, without its digits).
  template <class Item>
  void range_end(const Item& c) {
    if constexpr (requires { c.last_count; }) {
      if (c.last_count) {
        const std::string& first = c.first.name;
        const auto digits = first.find_last_not_of("0123456789");
        out_ += ".." + first.substr(0, digits == std::string::npos ? 0 : digits + 1) + "{" +
                c.last_count->name + "}";
        return;
      }
    }
    if (c.last) out_ += ".." + c.last->name;
  }

  void item(const ast::Domain& x) { out_ += "domain " + x.name.name + ";\n"; }

  void item(const ast::Include& x) {
    out_ += "include ";
    string_literal(x.path);
    out_ += ";\n";
  }

  void item(const ast::TypeDecl& x) {
    out_ += "type " + x.name.name;
    if (!x.supertypes.empty()) {
      out_ += " < ";
      list(x.supertypes, [this](const ast::Identifier& t) { out_ += t.name; });
    }
    out_ += ";\n";
  }

  void item(const ast::Constants& x) {
    out_ += "constants {\n";
    for (const ast::ConstantGroup& g : x.groups) {
      if (g.items.empty())
        throw Error("cannot write a constant group without constants" + where(g.location));
      indent(1);
      list(g.items, [this](const ast::ConstantItem& c) {
        out_ += c.first.name;
        range_end(c);
      });
      out_ += " : " + g.type.name + ";\n";
    }
    out_ += "}\n";
  }

  void item(const ast::PredicateDecl& x) {
    if (x.signatures.empty())
      throw Error("cannot write a predicate declaration without predicates" + where(x.location));
    out_ += ast::to_string(x.kind);
    out_ += ' ';
    list(x.signatures, [this](const ast::Signature& s) {
      out_ += s.name.name;
      if (s.argument_types.empty()) return;
      out_ += '(';
      list(s.argument_types, [this](const ast::Identifier& t) { out_ += t.name; });
      out_ += ')';
    });
    out_ += ";\n";
  }

  void item(const ast::Observe& x) {
    if (x.predicates.empty())
      throw Error("cannot write an observe item without predicates" + where(x.location));
    out_ += "observe ";
    list(x.predicates, [this](const ast::Identifier& p) { out_ += p.name; });
    out_ += ";\n";
  }

  void item(const ast::Facts& x) {
    if (x.include && x.include->resolved_path.empty()) {
      out_ += "facts include ";
      string_literal(x.include->path);
      out_ += ";\n";
      return;
    }
    out_ += "facts {\n";
    for (const ast::GroundAtom& a : x.atoms) {
      indent(1);
      ground_atom(a);
      out_ += ";\n";
    }
    out_ += "}\n";
  }

  void item(const ast::KnowledgeBase& x) {
    if (x.include && x.include->resolved_path.empty()) {
      out_ += "kb include ";
      string_literal(x.include->path);
      out_ += ";\n";
      return;
    }
    out_ += "kb ";
    prolog(x.code);
    out_ += '\n';
  }

  void item(const ast::Constraint& x) {
    out_ += "constraint " + x.name.name + ' ';
    prolog(x.goal);
    out_ += ";\n";
  }

  void item(const ast::Action& x) {
    out_ += "action " + x.name.name;
    if (!x.parameters.empty()) {
      out_ += '(';
      params(x.parameters);
      out_ += ')';
    }
    out_ += " {\n";
    if (x.precondition) {
      indent(1);
      out_ += "pre ";
      prolog(*x.precondition);
      out_ += ";\n";
    }
    if (x.outcome_generator) {
      indent(1);
      out_ += "outcomes ";
      prolog(*x.outcome_generator);
      out_ += ";\n";
    } else if (x.outcomes.empty()) {
      throw Error("cannot write the action '" + x.name.name + "' without outcomes" +
                  where(x.location));
    }
    for (const ast::Outcome& o : x.outcomes) {
      indent(1);
      out_ += "outcome " + number(o.probability) + " {\n";
      atom_line(2, "add", o.add);
      atom_line(2, "del", o.del);
      effects(2, o.effects);
      indent(1);
      out_ += "}\n";
    }
    out_ += "}\n";
  }

  void item(const ast::Reward& x) {
    out_ += "reward " + number(x.value);
    if (x.action) {
      out_ += " on ";
      atom(*x.action);
    }
    if (x.condition) {
      out_ += " when ";
      prolog(*x.condition);
    }
    out_ += ";\n";
  }

  void item(const ast::Terminal& x) {
    out_ += "terminal ";
    prolog(x.condition);
    out_ += ";\n";
  }

  void item(const ast::Goal& x) {
    out_ += "goal ";
    prolog(x.condition);
    out_ += ";\n";
  }

  void item(const ast::Initial& x) {
    if (x.uniform) {
      if (x.templates.empty())
        throw Error("cannot write a uniform initial item without atoms" + where(x.location));
      out_ += "initial uniform { ";
      atoms(x.templates);
      out_ += " }";
      if (x.where) {
        out_ += " where ";
        prolog(*x.where);
      }
      out_ += ";\n";
      return;
    }
    out_ += "initial {\n";
    for (const ast::WeightedState& w : x.states) {
      indent(1);
      out_ += number(w.probability) + ": ";
      atoms(w.atoms);
      out_ += ";\n";
    }
    out_ += "}\n";
  }

  void item(const ast::Discount& x) { out_ += "discount " + number(x.value) + ";\n"; }

  void item(const ast::Horizon& x) {
    out_ += "horizon " + (x.spelling.empty() ? std::to_string(x.value) : x.spelling) + ";\n";
  }

  void item(const ast::Parameter& x) {
    out_ += "parameter " + x.name.name + " : " + x.type.name + " = " + x.default_value.name + ";\n";
  }
};

}  // namespace

std::string print(const ast::File& file) {
  return Printer().run(file);
}

}  // namespace rmdp::dsl
