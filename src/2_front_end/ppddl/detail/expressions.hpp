#pragma once
// The reading of names, typed lists, terms, formulas and effects from the S-expression tree
// (expressions.cpp), which the reader of definitions (reader.cpp) builds on.

#include <string>
#include <vector>

#include "model.hpp"
#include "sexp.hpp"
#include "source.hpp"

namespace rmdp::ppddl::detail {

/// A PPDDL name: a letter, then letters, digits, '-' and '_' (as mdpsim reads them).
bool is_name(const std::string& token);
/// A variable: '?' and a name.
bool is_variable(const std::string& token);

/// The elements of one list, read left to right.
class Cursor {
 public:
  Cursor(const Node& list, const Sources& sources) : list_(list), sources_(sources) {}

  bool done() const { return i_ >= list_.children.size(); }
  const Node& peek() const { return list_.children[i_]; }
  /// The next element; at the list's end, an error "expected WHAT" at its ')'.
  const Node& next(const std::string& what) {
    if (done()) sources_.fail(list_.close, "expected " + what);
    return list_.children[i_++];
  }
  /// An error "expected ')'" at the first element left.
  void finish() const {
    if (!done()) sources_.fail(peek().location, "expected ')'");
  }

 private:
  const Node& list_;
  const Sources& sources_;
  std::size_t i_ = 0;
};

/// Reads the parts of definitions, reporting "expected ..." at the offending element.
class ExpressionReader {
 public:
  explicit ExpressionReader(const Sources& sources) : sources_(sources) {}

  [[noreturn]] void fail(const Node& at, const std::string& message) const {
    sources_.fail(at.location, message);
  }
  Name name(const Node& node, const std::string& what) const;
  /// A type: a name or (either t1 ... tn).
  TypeRef type_ref(const Node& node) const;
  /// `a b - t c - (either t1 t2) d`: names (variables when `variables`) with their types.
  std::vector<Typed> typed_list(Cursor& c, bool variables) const;
  std::vector<Typed> typed_list_node(const Node& node, bool variables) const;
  Term term(const Node& n) const;
  Atom atom(const Node& list) const;
  dsl::ast::Number number(const Node& n, const std::string& what) const;
  Formula formula(const Node& node) const;
  Effect effect(const Node& node) const;

 protected:
  const Sources& sources_;

 private:
  Effect reward_effect(const Node& node, const std::string& op) const;
};

}  // namespace rmdp::ppddl::detail
