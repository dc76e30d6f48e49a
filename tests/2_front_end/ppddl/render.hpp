#pragma once
// The lowered syntax tree as DSL-like text, one item per line, so that a test states the whole
// lowering of a small domain at once. Locations are not shown (tests check them separately).

#include <string>
#include <variant>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"

namespace rmdp::test::ppddl {

namespace ast = rmdp::dsl::ast;

inline std::string render(const ast::Atom& a) {
  std::string out = a.predicate.name;
  if (a.arguments.empty()) return out;
  out += "(";
  for (std::size_t i = 0; i < a.arguments.size(); ++i) out += (i ? ", " : "") + a.arguments[i].text;
  return out + ")";
}

inline std::string render(const std::vector<ast::Atom>& atoms) {
  std::string out;
  for (std::size_t i = 0; i < atoms.size(); ++i) out += (i ? ", " : "") + render(atoms[i]);
  return out;
}

inline std::string render(const std::vector<ast::Effect>& effects);

inline std::string render(const ast::ActionParam& p) {
  return p.variable.name + " : " + p.type.name;
}

inline std::string render(const ast::Effect& e) {
  struct Visitor {
    std::string operator()(const ast::AddEffect& x) const { return "add " + render(x.atoms) + ";"; }
    std::string operator()(const ast::DelEffect& x) const { return "del " + render(x.atoms) + ";"; }
    std::string operator()(const ast::RewardEffect& x) const {
      return "reward " + x.value.spelling + ";";
    }
    std::string operator()(const ast::WhenEffect& x) const {
      return "when {| " + x.condition.text + " |} { " + render(x.effects) + "}";
    }
    std::string operator()(const ast::ForallEffect& x) const {
      std::string vars;
      for (std::size_t i = 0; i < x.variables.size(); ++i)
        vars += (i ? ", " : "") + render(x.variables[i]);
      return "forall (" + vars + ") { " + render(x.effects) + "}";
    }
    std::string operator()(const ast::ProbabilisticEffect& x) const {
      std::string out = "probabilistic { ";
      for (const auto& b : x.branches)
        out += b.probability.spelling + " { " + render(b.effects) + "} ";
      return out + "}";
    }
  };
  return std::visit(Visitor{}, e.node);
}

inline std::string render(const std::vector<ast::Effect>& effects) {
  std::string out;
  for (const ast::Effect& e : effects) out += render(e) + " ";
  return out;
}

inline std::string render(const ast::Item& item) {
  struct Visitor {
    std::string operator()(const ast::Domain& x) const { return "domain " + x.name.name + ";"; }
    std::string operator()(const ast::Include& x) const { return "include " + x.path + ";"; }
    std::string operator()(const ast::TypeDecl& x) const {
      std::string out = "type " + x.name.name;
      for (std::size_t i = 0; i < x.supertypes.size(); ++i)
        out += (i ? ", " : " < ") + x.supertypes[i].name;
      return out + ";";
    }
    std::string operator()(const ast::Constants& x) const {
      std::string out = "constants {";
      for (const auto& g : x.groups) {
        out += " ";
        for (std::size_t i = 0; i < g.items.size(); ++i)
          out += (i ? ", " : "") + g.items[i].first.name;
        out += " : " + g.type.name + ";";
      }
      return out + " }";
    }
    std::string operator()(const ast::PredicateDecl& x) const {
      std::string out = std::string(ast::to_string(x.kind)) + " ";
      for (const auto& s : x.signatures) {
        out += s.name.name;
        if (!s.argument_types.empty()) {
          out += "(";
          for (std::size_t i = 0; i < s.argument_types.size(); ++i)
            out += (i ? ", " : "") + s.argument_types[i].name;
          out += ")";
        }
      }
      return out + ";";
    }
    std::string operator()(const ast::Observe&) const { return "observe;"; }
    std::string operator()(const ast::Facts& x) const {
      std::string out = "facts {";
      for (const auto& a : x.atoms) {
        out += " " + a.predicate.name;
        if (!a.arguments.empty()) {
          out += "(";
          for (std::size_t i = 0; i < a.arguments.size(); ++i)
            out += (i ? ", " : "") + a.arguments[i].name;
          out += ")";
        }
        out += ";";
      }
      return out + " }";
    }
    std::string operator()(const ast::KnowledgeBase&) const { return "kb;"; }
    std::string operator()(const ast::Constraint&) const { return "constraint;"; }
    std::string operator()(const ast::Action& x) const {
      std::string out = "action " + x.name.name;
      if (!x.parameters.empty()) {
        out += "(";
        for (std::size_t i = 0; i < x.parameters.size(); ++i)
          out += (i ? ", " : "") + render(x.parameters[i]);
        out += ")";
      }
      out += " {";
      if (x.precondition) out += " pre {| " + x.precondition->text + " |}";
      for (const auto& o : x.outcomes) {
        out += " outcome " + o.probability.spelling + " { ";
        if (!o.add.empty()) out += "add " + render(o.add) + "; ";
        if (!o.del.empty()) out += "del " + render(o.del) + "; ";
        out += render(o.effects) + "}";
      }
      return out + " }";
    }
    std::string operator()(const ast::Reward& x) const {
      std::string out = "reward " + x.value.spelling;
      if (x.action) out += " on " + render(*x.action);
      if (x.condition) out += " when {| " + x.condition->text + " |}";
      return out + ";";
    }
    std::string operator()(const ast::Terminal& x) const {
      return "terminal {| " + x.condition.text + " |};";
    }
    std::string operator()(const ast::Goal& x) const {
      return "goal {| " + x.condition.text + " |};";
    }
    std::string operator()(const ast::Initial& x) const {
      std::string out = "initial {";
      for (const auto& s : x.states)
        out += " " + s.probability.spelling + ": " + render(s.atoms) + ";";
      return out + " }";
    }
    std::string operator()(const ast::Discount& x) const {
      return "discount " + x.value.spelling + ";";
    }
    std::string operator()(const ast::Horizon& x) const { return "horizon " + x.spelling + ";"; }
    std::string operator()(const ast::Parameter&) const { return "parameter;"; }
  };
  return std::visit(Visitor{}, item);
}

inline std::string render(const ast::File& file) {
  std::string out;
  for (const ast::Item& item : file.items) out += render(item) + "\n";
  return out;
}

}  // namespace rmdp::test::ppddl
