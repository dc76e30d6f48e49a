// print(): the text of a syntax tree parses back to the same tree up to locations, on every
// shipped domain, the documentation's examples and a file holding every kind of node.
#include <catch2/catch.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/dsl/printer.hpp"

using namespace rmdp::dsl;
namespace fs = std::filesystem;

namespace {

// Locations (and what an include resolved to) cleared, so that trees compare by content only.
void clear(ast::SourceLocation& l) {
  l = {};
}
void clear(ast::SourceText& t) {
  clear(t.start);
}
void clear(ast::Identifier& i) {
  clear(i.location);
}
void clear(ast::Number& n) {
  clear(n.location);
}
void clear(ast::Term& t) {
  clear(t.location);
}
void clear(ast::Atom& a) {
  clear(a.location);
  clear(a.predicate);
  for (ast::Term& t : a.arguments) clear(t);
}
void clear(ast::GroundAtom& a) {
  clear(a.location);
  clear(a.predicate);
  for (ast::Identifier& c : a.arguments) clear(c);
}
void clear(ast::ActionParam& p) {
  clear(p.location);
  clear(p.variable);
  clear(p.type);
}
void clear(std::vector<ast::Effect>& effects);
void clear(ast::Effect& e) {
  std::visit(
      [](auto& x) {
        using T = std::decay_t<decltype(x)>;
        clear(x.location);
        if constexpr (std::is_same_v<T, ast::AddEffect> || std::is_same_v<T, ast::DelEffect>)
          for (ast::Atom& a : x.atoms) clear(a);
        if constexpr (std::is_same_v<T, ast::RewardEffect>) clear(x.value);
        if constexpr (std::is_same_v<T, ast::WhenEffect>) {
          clear(x.condition);
          clear(x.effects);
        }
        if constexpr (std::is_same_v<T, ast::ForallEffect>) {
          for (ast::ActionParam& p : x.variables) clear(p);
          clear(x.effects);
        }
        if constexpr (std::is_same_v<T, ast::ProbabilisticEffect>)
          for (ast::ProbabilisticBranch& b : x.branches) {
            clear(b.location);
            clear(b.probability);
            clear(b.effects);
          }
      },
      e.node);
}
void clear(std::vector<ast::Effect>& effects) {
  for (ast::Effect& e : effects) clear(e);
}

void clear_item(ast::Item& item) {
  std::visit(
      [](auto& x) {
        using T = std::decay_t<decltype(x)>;
        clear(x.location);
        if constexpr (std::is_same_v<T, ast::Domain>) clear(x.name);
        if constexpr (std::is_same_v<T, ast::Include>) clear(x.path_location);
        if constexpr (std::is_same_v<T, ast::TypeDecl>) {
          clear(x.name);
          for (ast::Identifier& t : x.supertypes) clear(t);
        }
        if constexpr (std::is_same_v<T, ast::Constants>)
          for (ast::ConstantGroup& g : x.groups) {
            clear(g.location);
            clear(g.type);
            for (ast::ConstantItem& c : g.items) {
              clear(c.location);
              clear(c.first);
              if (c.last) clear(*c.last);
              if (c.last_count) clear(*c.last_count);
            }
          }
        if constexpr (std::is_same_v<T, ast::PredicateDecl>)
          for (ast::Signature& s : x.signatures) {
            clear(s.location);
            clear(s.name);
            for (ast::Identifier& t : s.argument_types) clear(t);
          }
        if constexpr (std::is_same_v<T, ast::Observe>)
          for (ast::Identifier& p : x.predicates) clear(p);
        if constexpr (std::is_same_v<T, ast::Facts>) {
          if (x.include && !x.include->resolved_path.empty()) x.include.reset();
          if (x.include) clear(x.include->location);
          for (ast::GroundAtom& a : x.atoms) clear(a);
        }
        if constexpr (std::is_same_v<T, ast::KnowledgeBase>) {
          if (x.include && !x.include->resolved_path.empty()) x.include.reset();
          if (x.include) clear(x.include->location);
          clear(x.code);
        }
        if constexpr (std::is_same_v<T, ast::Constraint>) {
          clear(x.name);
          clear(x.goal);
        }
        if constexpr (std::is_same_v<T, ast::Action>) {
          clear(x.name);
          for (ast::ActionParam& p : x.parameters) clear(p);
          if (x.precondition) clear(*x.precondition);
          if (x.outcome_generator) clear(*x.outcome_generator);
          for (ast::Outcome& o : x.outcomes) {
            clear(o.location);
            clear(o.probability);
            for (ast::Atom& a : o.add) clear(a);
            for (ast::Atom& a : o.del) clear(a);
            clear(o.effects);
          }
        }
        if constexpr (std::is_same_v<T, ast::Reward>) {
          clear(x.value);
          if (x.condition) clear(*x.condition);
          if (x.action) clear(*x.action);
        }
        if constexpr (std::is_same_v<T, ast::Terminal> || std::is_same_v<T, ast::Goal>)
          clear(x.condition);
        if constexpr (std::is_same_v<T, ast::Initial>) {
          for (ast::Atom& a : x.templates) clear(a);
          if (x.where) clear(*x.where);
          for (ast::WeightedState& w : x.states) {
            clear(w.location);
            clear(w.probability);
            for (ast::Atom& a : w.atoms) clear(a);
          }
        }
        if constexpr (std::is_same_v<T, ast::Discount>) clear(x.value);
        if constexpr (std::is_same_v<T, ast::Parameter>) {
          clear(x.name);
          clear(x.type);
          clear(x.default_value);
        }
      },
      item);
}

ast::File without_locations(ast::File file) {
  file.path.clear();
  for (ast::Item& item : file.items) clear_item(item);
  return file;
}

// The printed text of `file` parses back to `file` up to locations; returns the text.
std::string check_round_trip(const ast::File& file) {
  const std::string text = print(file);
  INFO("printed:\n" << text);
  const ast::File again = parse_text(text, "printed.rmdp");
  CHECK(again.items.size() == file.items.size());
  CHECK(without_locations(again) == without_locations(file));
  // Printing is a fixed point after one round.
  CHECK(print(again) == text);
  return text;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The ```rmdp blocks of a Markdown text.
std::vector<std::string> rmdp_blocks(const std::string& markdown) {
  std::vector<std::string> blocks;
  std::istringstream in(markdown);
  std::string line;
  bool inside = false;
  std::string current;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(' ');
    const std::string t = first == std::string::npos ? "" : line.substr(first);
    if (!inside && t.substr(0, t.find_last_not_of(" \r") + 1) == "```rmdp") {
      inside = true;
      current.clear();
    } else if (inside && t.rfind("```", 0) == 0) {
      blocks.push_back(current);
      inside = false;
    } else if (inside) {
      current += line + '\n';
    }
  }
  return blocks;
}

}  // namespace

TEST_CASE("the printed shipped domains parse back to the same trees with includes inline",
          "[dsl][printer]") {
  const fs::path root = RMDP_SOURCE_DIR;
  std::vector<fs::path> files;
  for (const fs::path& dir :
       {root / "domains", root / "tests/5_applications/cli/data", root / "examples"}) {
    for (const auto& entry : fs::recursive_directory_iterator(dir))
      if (entry.path().extension() == ".rmdp") files.push_back(entry.path());
  }
  REQUIRE(files.size() >= 5);
  for (const fs::path& path : files) {
    if (path.filename() == "syntax_error.rmdp") continue;
    INFO(path.string());
    const ast::File file = parse_file(path);
    const std::string text = check_round_trip(file);
    // Included files are written inline: the text stands alone.
    CHECK(text.find("\nkb include") == std::string::npos);
    CHECK(text.find("\nfacts include") == std::string::npos);
    CHECK(text.find("\ninclude") == std::string::npos);
  }
}

TEST_CASE("the printed examples of docs/dsl.md parse back to the same trees", "[dsl][printer]") {
  const std::vector<std::string> blocks =
      rmdp_blocks(read(fs::path(RMDP_SOURCE_DIR) / "docs" / "dsl.md"));
  REQUIRE(blocks.size() >= 15);
  for (const std::string& block : blocks) {
    INFO(block);
    check_round_trip(parse_text(block, "block.rmdp"));
  }
}

TEST_CASE("the printer writes every item, numbers as spelled and Prolog text verbatim",
          "[dsl][printer]") {
  const std::string source = R"(domain every_item;
include "more.rmdp";
type place;
type room < place;
constants { r01..r03 : room; 007, hall : place; }
fluent at(place), lit;
derived near(place, place);
static door(place, place);
action go(place), wait;
observe at, near;
facts { door(r1, hall); door(hall, r1); }
facts include "doors.facts";
kb {| near(X, Y) :- door(X, Y).
% a comment, kept
|}
kb include "extra.pl";
constraint one {| at(X), at(Y), X \== Y |};
action go(To : place, Via: place) {
  pre {| at(F), door(F, To) |}
  outcome 0.80 { add at(To); del at(F); add lit; }
  outcome 2e-1 { }
}
action wait { outcomes {| Outcomes = [1.0-[]] |} }
reward -0.5 on go;
reward 1.0E+1 when {| at(hall) |};
goal {| at(hall) |};
initial uniform { at(r1), lit } where {| true |};
initial { 0.5: at(r1); 0.5: ; }
discount 0.950;
horizon +20;
parameter start : room = r1;
)";
  const ast::File file = parse_text(source, "every.rmdp");
  const std::string text = check_round_trip(file);
  CHECK(text.find("outcome 0.80 {\n    add at(To), lit;\n    del at(F);\n  }") !=
        std::string::npos);
  CHECK(text.find("kb {| near(X, Y) :- door(X, Y).\n% a comment, kept\n|}") != std::string::npos);
  CHECK(text.find("reward 1.0E+1 when") != std::string::npos);
  CHECK(text.find("horizon +20;") != std::string::npos);
  CHECK(text.find("facts include \"doors.facts\";") != std::string::npos);
}

TEST_CASE("the printer writes nested effects, reward patterns and terminal items",
          "[dsl][printer]") {
  // Built by hand: the trees a lowered PPDDL domain holds.
  auto num = [](double v, std::string spelling = "") {
    ast::Number n;
    n.value = v;
    n.spelling = std::move(spelling);
    return n;
  };
  auto atom = [](std::string p, std::vector<std::string> args) {
    ast::Atom a;
    a.predicate.name = std::move(p);
    for (std::string& x : args) {
      ast::Term t;
      t.kind = !x.empty() && (x[0] == '_' || std::isupper(static_cast<unsigned char>(x[0])))
                   ? ast::Term::Kind::variable
                   : ast::Term::Kind::constant;
      t.text = std::move(x);
      a.arguments.push_back(std::move(t));
    }
    return a;
  };
  ast::Action move;
  move.name.name = "move";
  ast::ActionParam x;
  x.variable.name = "X";
  x.type.name = "cell";
  move.parameters = {x};
  ast::Outcome o;
  o.probability = num(1.0, "1");
  o.add = {atom("at", {"X"})};
  ast::ProbabilisticBranch b1{
      {}, num(0.25), {ast::Effect{ast::AddEffect{{}, {atom("slipped", {})}}}}};
  ast::ProbabilisticBranch b2{{}, num(0.5, "0.50"), {ast::Effect{ast::RewardEffect{{}, num(-2)}}}};
  ast::WhenEffect when{{},
                       ast::SourceText{"on(B, X)", {}},
                       {ast::Effect{ast::DelEffect{{}, {atom("on", {"B", "X"})}}}}};
  ast::ActionParam box;
  box.variable.name = "B";
  box.type.name = "box";
  o.effects = {ast::Effect{ast::RewardEffect{{}, num(-1)}},
               ast::Effect{ast::ForallEffect{{}, {box}, {ast::Effect{when}}}},
               ast::Effect{ast::ProbabilisticEffect{{}, {b1, b2}}}};
  move.outcomes = {o};
  ast::Reward pattern;
  pattern.value = num(10);
  pattern.action = atom("deliver", {"P", "d1"});
  pattern.condition = ast::SourceText{" wants(P, d1) ", {}};
  ast::Terminal terminal{{}, ast::SourceText{"fuel(0)", {}}};
  ast::TypeDecl sub;
  sub.name.name = "sub";
  sub.supertypes = {ast::Identifier{"cell", {}}, ast::Identifier{"level", {}}};
  ast::File file;
  file.items = {sub, move, pattern, terminal};

  const std::string text = print(file);
  CHECK(text ==
        "type sub < cell, level;\n"
        "\n"
        "action move(X : cell) {\n"
        "  outcome 1 {\n"
        "    add at(X);\n"
        "    reward -1;\n"
        "    forall (B : box) {\n"
        "      when {|on(B, X)|} {\n"
        "        del on(B, X);\n"
        "      }\n"
        "    }\n"
        "    probabilistic {\n"
        "      0.25 {\n"
        "        add slipped;\n"
        "      }\n"
        "      0.50 {\n"
        "        reward -2;\n"
        "      }\n"
        "    }\n"
        "  }\n"
        "}\n"
        "\n"
        "reward 10 on deliver(P, d1) when {| wants(P, d1) |};\n"
        "terminal {|fuel(0)|};\n");
}

TEST_CASE("the printer refuses trees that have no DSL text", "[dsl][printer]") {
  ast::File file;
  ast::Goal goal;
  goal.condition.text = "X = '|}'";
  file.items = {goal};
  CHECK_THROWS_WITH(print(file), Catch::Contains("holding '|}'"));
  ast::Discount discount;
  discount.value.value = std::numeric_limits<double>::infinity();
  file.items = {discount};
  CHECK_THROWS_WITH(print(file), Catch::Contains("cannot write the number"));
  ast::Action action;
  action.name.name = "a";
  file.items = {action};
  CHECK_THROWS_WITH(print(file), Catch::Contains("without outcomes"));
  ast::Outcome outcome;
  outcome.probability.spelling = "1";
  outcome.effects = {ast::Effect{ast::ProbabilisticEffect{}}};
  action.outcomes = {outcome};
  file.items = {action};
  CHECK_THROWS_WITH(print(file), Catch::Contains("probabilistic effect without branches"));
  // A number without spelling: the shortest text that reads back to it.
  discount.value.value = 0.1;
  file.items = {discount};
  CHECK(print(file) == "discount 0.1;\n");
}

TEST_CASE("the printed nested effects, reward patterns and terminal items parse back",
          "[dsl][printer]") {
  const std::string source = R"(domain effects;
action move(X : cell, Y : cell) {
  pre {| adjacent(X, Y) |}
  outcome 0.9 {
    add at(Y); del at(X);
    reward -1;
    when {| wet(X) |} { del dry(X); reward -0.5; }
    forall (B : box, C : cell) { when {| on(B, X) |} { del on(B, X); add on(B, Y); } }
    probabilistic { 0.25 { add slipped; } 0.5 { reward -2; probabilistic { 1e-1 { del at(Y); } } } }
  }
  outcome 0.1 { }
}
reward -0.5 on move(c2, Y);
reward 10 on deliver(P, D) when {| wants(P, D) |};
reward 1 on wait;
terminal {| fuel(0) |};
)";
  const ast::File file = parse_text(source, "effects.rmdp");
  const std::string text = check_round_trip(file);
  CHECK(text.find("    forall (B : box, C : cell) {\n      when {| on(B, X) |} {\n") !=
        std::string::npos);
  CHECK(text.find("          1e-1 {\n            del at(Y);\n") != std::string::npos);
  CHECK(text.find("reward -0.5 on move(c2, Y);\n") != std::string::npos);
  CHECK(text.find("terminal {| fuel(0) |};\n") != std::string::npos);
}
