#include <sys/stat.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <variant>

#include "rmdp/2_front_end/dsl/ast.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "support/golden_files.hpp"

namespace fs = std::filesystem;
using namespace rmdp::dsl;

namespace {

// A small blocks world that uses every construct of the grammar (but the include forms).
const char* const blocks_world = R"(// Blocks world: every construct of the DSL.
domain blocks;

/* Types, with
   a supertype. */
type object;
type block < object;
type table < object;
type level;

constants {
  a, b c : block;
  c1..c3 : block;
  t1 : table;
  0..2 : level;
}

fluent on(block, object), clear(object);
fluent holding(block), handempty;
derived above(block, object);
static level_of(block, level);
action move(block, object);
observe on, clear;

facts {
  level_of(a, 0);
  level_of(c1, 2);
}

kb {|
above(X, Y) :- on(X, Y).
above(X, Z) :- on(X, Y), above(Y, Z).
|}

constraint no_cycle {| above(X, X) |};

action move(X: block, Y: object) {
  pre {| clear(X), clear(Y), X \== Y |};
  outcome 0.9 { add on(X, Y), clear(_Old); del clear(Y); del on(X, _Old); }
  outcome 0.1 { }
}

action shuffle {
  outcomes {| shuffle_outcome(Prob, Add, Del) |}
}

reward -0.04 when {| \+ on(a, b) |};
reward 1e1 on move;
goal {| on(a, b), on(b, c1) |};
initial uniform { on(X, Y), clear(X) } where {| tower(X, Y) |};
initial { 0.5: on(a, t1), handempty; 0.5 : ; }
discount 0.9;
horizon 40;
parameter target : block = c2;
)";

template <typename T>
const T& item(const ast::File& file, std::size_t index) {
  REQUIRE(index < file.items.size());
  const T* node = std::get_if<T>(&file.items[index]);
  REQUIRE(node != nullptr);
  return *node;
}

ast::SourceLocation at(std::size_t line, std::size_t column,
                       const std::string& file = "blocks.rmdp") {
  return {file, line, column};
}

// what() of the SyntaxError thrown by `f`, or "" if it throws none.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SyntaxError& e) {
    return e.what();
  }
  return "";
}

std::string text_error(const std::string& text) {
  return error_of([&] { parse_text(text, "t.rmdp"); });
}

// A fresh folder under the system's temporary folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    std::random_device seed;
    path_ = fs::temp_directory_path() /
            ("rmdp-dsl-test-" + std::to_string(seed()) + "-" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }

  fs::path write(const std::string& name, const std::string& content) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

 private:
  fs::path path_;
};

}  // namespace

TEST_CASE("a blocks world using every construct parses to the expected tree", "[dsl][parser]") {
  const ast::File file = parse_text(blocks_world, "blocks.rmdp");
  CHECK(file.path == "blocks.rmdp");
  REQUIRE(file.items.size() == 25);

  CHECK(item<ast::Domain>(file, 0) == ast::Domain{at(2, 1), {"blocks", at(2, 8)}});
  CHECK(item<ast::TypeDecl>(file, 1) == ast::TypeDecl{at(6, 1), {"object", at(6, 6)}, {}});
  CHECK(item<ast::TypeDecl>(file, 2) ==
        ast::TypeDecl{at(7, 1), {"block", at(7, 6)}, {ast::Identifier{"object", at(7, 14)}}});
  CHECK(item<ast::TypeDecl>(file, 4).name.name == "level");

  const auto& constants = item<ast::Constants>(file, 5);
  CHECK(constants.location == at(11, 1));
  REQUIRE(constants.groups.size() == 4);
  const auto& first = constants.groups[0];
  CHECK(first.location == at(12, 3));
  CHECK(first.type == ast::Identifier{"block", at(12, 12)});
  REQUIRE(first.items.size() == 3);
  CHECK(first.items[0] == ast::ConstantItem{at(12, 3), {"a", at(12, 3)}, {}});
  CHECK(first.items[1].first.name == "b");
  CHECK(first.items[2] == ast::ConstantItem{at(12, 8), {"c", at(12, 8)}, {}});
  const auto& range = constants.groups[1].items.at(0);
  CHECK(range.is_range());
  CHECK(range.first == ast::Identifier{"c1", at(13, 3)});
  CHECK(range.last == ast::Identifier{"c3", at(13, 7)});
  CHECK(ast::expand(range) == std::vector<std::string>{"c1", "c2", "c3"});
  CHECK(constants.groups[2].type.name == "table");
  CHECK(ast::expand(constants.groups[3].items.at(0)) == std::vector<std::string>{"0", "1", "2"});
  CHECK(constants.groups[3].type.name == "level");

  const auto& fluents = item<ast::PredicateDecl>(file, 6);
  CHECK(fluents.kind == ast::PredicateKind::fluent);
  REQUIRE(fluents.signatures.size() == 2);
  CHECK(fluents.signatures[0] == ast::Signature{at(18, 8),
                                                {"on", at(18, 8)},
                                                {{"block", at(18, 11)}, {"object", at(18, 18)}}});
  CHECK(fluents.signatures[1].name.name == "clear");
  const auto& fluents2 = item<ast::PredicateDecl>(file, 7);
  REQUIRE(fluents2.signatures.size() == 2);
  CHECK(fluents2.signatures[1].name.name == "handempty");
  CHECK(fluents2.signatures[1].argument_types.empty());
  CHECK(item<ast::PredicateDecl>(file, 8).kind == ast::PredicateKind::derived);
  CHECK(item<ast::PredicateDecl>(file, 9).kind == ast::PredicateKind::static_);
  const auto& actions = item<ast::PredicateDecl>(file, 10);
  CHECK(actions.kind == ast::PredicateKind::action);
  CHECK(actions.signatures.at(0).name.name == "move");
  CHECK(std::string(ast::to_string(actions.kind)) == "action");

  const auto& observe = item<ast::Observe>(file, 11);
  REQUIRE(observe.predicates.size() == 2);
  CHECK(observe.predicates[1] == ast::Identifier{"clear", at(23, 13)});

  const auto& facts = item<ast::Facts>(file, 12);
  CHECK_FALSE(facts.include);
  REQUIRE(facts.atoms.size() == 2);
  CHECK(facts.atoms[0] == ast::GroundAtom{at(26, 3),
                                          {"level_of", at(26, 3)},
                                          {{"a", at(26, 12)}, {"0", at(26, 15)}}});

  const auto& kb = item<ast::KnowledgeBase>(file, 13);
  CHECK_FALSE(kb.include);
  CHECK(kb.code.text == "\nabove(X, Y) :- on(X, Y).\nabove(X, Z) :- on(X, Y), above(Y, Z).\n");
  CHECK(kb.code.start == at(30, 6));

  const auto& constraint = item<ast::Constraint>(file, 14);
  CHECK(constraint.name.name == "no_cycle");
  CHECK(constraint.goal == ast::SourceText{" above(X, X) ", at(35, 23)});

  const auto& move = item<ast::Action>(file, 15);
  CHECK(move.location == at(37, 1));
  CHECK(move.name == ast::Identifier{"move", at(37, 8)});
  REQUIRE(move.parameters.size() == 2);
  CHECK(move.parameters[0] ==
        ast::ActionParam{at(37, 13), {"X", at(37, 13)}, {"block", at(37, 16)}});
  CHECK(move.parameters[1].variable.name == "Y");
  CHECK(move.parameters[1].type.name == "object");
  REQUIRE(move.precondition);
  CHECK(*move.precondition == ast::SourceText{" clear(X), clear(Y), X \\== Y ", at(38, 9)});
  CHECK_FALSE(move.outcome_generator);
  REQUIRE(move.outcomes.size() == 2);
  const auto& o1 = move.outcomes[0];
  CHECK(o1.location == at(39, 3));
  CHECK(o1.probability == ast::Number{0.9, "0.9", at(39, 11)});
  REQUIRE(o1.add.size() == 2);
  CHECK(o1.add[0] == ast::Atom{at(39, 21),
                               {"on", at(39, 21)},
                               {{ast::Term::Kind::variable, "X", at(39, 24)},
                                {ast::Term::Kind::variable, "Y", at(39, 27)}}});
  CHECK(o1.add[1].arguments.at(0).is_variable());
  CHECK(o1.add[1].arguments.at(0).text == "_Old");
  REQUIRE(o1.del.size() == 2);
  CHECK(o1.del[0].predicate.name == "clear");
  CHECK(o1.del[1].predicate.name == "on");
  CHECK(move.outcomes[1].probability.value == 0.1);
  CHECK(move.outcomes[1].add.empty());
  CHECK(move.outcomes[1].del.empty());

  const auto& shuffle = item<ast::Action>(file, 16);
  CHECK(shuffle.parameters.empty());
  CHECK_FALSE(shuffle.precondition);
  CHECK(shuffle.outcomes.empty());
  REQUIRE(shuffle.outcome_generator);
  CHECK(shuffle.outcome_generator->text == " shuffle_outcome(Prob, Add, Del) ");

  const auto& step = item<ast::Reward>(file, 17);
  CHECK(step.value == ast::Number{-0.04, "-0.04", at(47, 8)});
  REQUIRE(step.condition);
  CHECK(step.condition->text == R"( \+ on(a, b) )");
  CHECK_FALSE(step.action);
  const auto& bonus = item<ast::Reward>(file, 18);
  CHECK(bonus.value.value == 10.0);
  CHECK(bonus.value.spelling == "1e1");
  CHECK_FALSE(bonus.condition);
  CHECK(bonus.action == ast::Atom{at(48, 15), ast::Identifier{"move", at(48, 15)}, {}});

  CHECK(item<ast::Goal>(file, 19).condition == ast::SourceText{" on(a, b), on(b, c1) ", at(49, 8)});

  const auto& uniform = item<ast::Initial>(file, 20);
  CHECK(uniform.uniform);
  REQUIRE(uniform.templates.size() == 2);
  CHECK(uniform.templates[1].predicate.name == "clear");
  REQUIRE(uniform.where);
  CHECK(uniform.where->text == " tower(X, Y) ");
  CHECK(uniform.states.empty());
  const auto& listed = item<ast::Initial>(file, 21);
  CHECK_FALSE(listed.uniform);
  REQUIRE(listed.states.size() == 2);
  CHECK(listed.states[0].probability.value == 0.5);
  REQUIRE(listed.states[0].atoms.size() == 2);
  CHECK(listed.states[0].atoms[0].arguments.at(1) ==
        ast::Term{ast::Term::Kind::constant, "t1", at(51, 22)});
  CHECK(listed.states[0].atoms[1].arguments.empty());
  CHECK(listed.states[1].atoms.empty());

  CHECK(item<ast::Discount>(file, 22).value == ast::Number{0.9, "0.9", at(52, 10)});
  CHECK(item<ast::Horizon>(file, 23) == ast::Horizon{at(53, 1), 40, "40"});
  CHECK(
      item<ast::Parameter>(file, 24) ==
      ast::Parameter{at(54, 1), {"target", at(54, 11)}, {"block", at(54, 20)}, {"c2", at(54, 28)}});
  CHECK(ast::location_of(file.items[24]) == at(54, 1));
}

TEST_CASE("comments are blanks everywhere but inside Prolog blocks", "[dsl][parser]") {
  const ast::File file =
      parse_text(R"(/* leading */ domain /* inside */ d // trailing {| not a block
; fluent on ( /* types: */ block , // more
  block ) ;
goal {| on(a, b). // kept, /* kept */ % kept
|} ;)",
                 "c.rmdp");
  REQUIRE(file.items.size() == 3);
  CHECK(item<ast::Domain>(file, 0).name == ast::Identifier{"d", {"c.rmdp", 1, 35}});
  const auto& fluent = item<ast::PredicateDecl>(file, 1);
  CHECK(fluent.location == ast::SourceLocation{"c.rmdp", 2, 3});
  REQUIRE(fluent.signatures.at(0).argument_types.size() == 2);
  CHECK(fluent.signatures[0].argument_types[1].location == ast::SourceLocation{"c.rmdp", 3, 3});
  CHECK(item<ast::Goal>(file, 2).condition.text == " on(a, b). // kept, /* kept */ % kept\n");
}

TEST_CASE("the empty file and a file of comments have no items", "[dsl][parser]") {
  CHECK(parse_text("", "e.rmdp").items.empty());
  CHECK(parse_text("  // nothing\n/* at all */\n", "e.rmdp").items.empty());
}

TEST_CASE("parse_text leaves includes unresolved", "[dsl][parser]") {
  const ast::File file = parse_text(
      "include \"sub/x.rmdp\";\nfacts include \"f.txt\";\nkb include \"k\\\\\\\".pl\";\n",
      "u.rmdp");
  REQUIRE(file.items.size() == 3);
  CHECK(item<ast::Include>(file, 0) ==
        ast::Include{{"u.rmdp", 1, 1}, "sub/x.rmdp", {"u.rmdp", 1, 9}});
  const auto& facts = item<ast::Facts>(file, 1);
  CHECK(facts.atoms.empty());
  REQUIRE(facts.include);
  CHECK(facts.include->path == "f.txt");
  CHECK(facts.include->location == ast::SourceLocation{"u.rmdp", 2, 15});
  CHECK(facts.include->resolved_path.empty());
  const auto& kb = item<ast::KnowledgeBase>(file, 2);
  REQUIRE(kb.include);
  CHECK(kb.include->path == "k\\\".pl");  // escapes \\ and \" resolved
  CHECK(kb.code.text.empty());
}

TEST_CASE("a type may list several supertypes", "[dsl][parser]") {
  const ast::File file = parse_text("type sub < cell, level ,place;", "t.rmdp");
  const auto& t = item<ast::TypeDecl>(file, 0);
  REQUIRE(t.supertypes.size() == 3);
  CHECK(t.supertypes[0] == ast::Identifier{"cell", {"t.rmdp", 1, 12}});
  CHECK(t.supertypes[1] == ast::Identifier{"level", {"t.rmdp", 1, 18}});
  CHECK(t.supertypes[2].name == "place");
  CHECK_THROWS_WITH(parse_text("type sub < cell,;", "t.rmdp"),
                    Catch::Matchers::Contains("1:17: error: expected a type name"));
  CHECK_THROWS_WITH(parse_text("type sub < cell level;", "t.rmdp"),
                    Catch::Matchers::Contains("1:17: error: expected '<' or ';'"));
}

TEST_CASE("amounts name numeric task parameters, and ranges may end at a count parameter",
          "[dsl][parser]") {
  const ast::File file = parse_text(
      "parameter slip : number = 0.25; parameter n : count = 4;\n"
      "constants { c1..c{n} 1..{n} p01..p{n} : cell; }\n"
      "action a { outcome 1 - slip { reward slip; } outcome slip { } }\n"
      "reward -0.5 when {| true |}; reward step on a;",
      "p.rmdp");
  const auto& slip = item<ast::Parameter>(file, 0);
  CHECK(slip.type.name == "number");
  CHECK(slip.default_value == ast::Identifier{"0.25", {"p.rmdp", 1, 27}});
  CHECK(item<ast::Parameter>(file, 1).default_value.name == "4");
  const auto& items = item<ast::Constants>(file, 2).groups.at(0).items;
  REQUIRE(items.size() == 3);
  CHECK_FALSE(items[0].last);
  CHECK(items[0].last_count == ast::Identifier{"n", {"p.rmdp", 2, 19}});
  CHECK(items[0].is_range());
  CHECK(items[1].last_count->name == "n");
  CHECK(ast::expand(items[0], 3) == std::vector<std::string>{"c1", "c2", "c3"});
  CHECK(ast::expand(items[1], 0).empty());
  CHECK(ast::expand(items[2], 10) == std::vector<std::string>{"p01", "p02", "p03", "p04", "p05",
                                                              "p06", "p07", "p08", "p09", "p10"});
  CHECK_THROWS_WITH(ast::expand(items[2], 100),
                    Catch::Matchers::Contains("pads its constants to 2 digits, but n = 100"));
  const auto& a = item<ast::Action>(file, 3);
  REQUIRE(a.outcomes.size() == 2);
  const ast::Number& complement = a.outcomes[0].probability;
  CHECK(complement.parameter == "slip");
  CHECK(complement.complement);
  CHECK(complement.spelling == "1 - slip");
  CHECK(complement.location == ast::SourceLocation{"p.rmdp", 3, 20});
  CHECK(a.outcomes[1].probability.parameter == "slip");
  CHECK_FALSE(a.outcomes[1].probability.complement);
  REQUIRE(a.outcomes[0].effects.size() == 1);
  CHECK(std::get<ast::RewardEffect>(a.outcomes[0].effects[0].node).value.parameter == "slip");
  CHECK(item<ast::Reward>(file, 4).value.value == -0.5);
  CHECK_FALSE(item<ast::Reward>(file, 4).value.is_parameter());
  CHECK(item<ast::Reward>(file, 5).value.parameter == "step");
}

TEST_CASE("errors in amounts and count bounds", "[dsl][parser]") {
  const auto error = [](const std::string& text) {
    try {
      parse_text(text, "e.rmdp");
    } catch (const SyntaxError& e) {
      return std::to_string(e.location().column) + ": " + e.message();
    }
    return std::string("no error");
  };
  CHECK(error("action a { outcome 0.5 - slip { } }") ==
        "20: only the complement `1 - slip` of a numeric parameter may be written, not `0.5 - "
        "slip`");
  CHECK(error("constants { c1..d{n} : t; }") ==
        "13: invalid range 'c1..d{n}': the bounds have different prefixes ('c' and 'd')");
  CHECK(error("constants { c..c{n} : t; }") ==
        "13: invalid range 'c..c{n}': the first bound must end in digits");
  CHECK(error("reward when {| true |};") == "8: expected a number or a numeric parameter");
  CHECK(error("parameter p : number = ;") == "24: expected a constant or a number");
}

TEST_CASE("ranges: integer, prefixed and zero-padded, and bounds may be equal", "[dsl][parser]") {
  const ast::File file = parse_text("constants { 7..7 x8..x11 p08..p10 : t; }", "r.rmdp");
  const auto& items = item<ast::Constants>(file, 0).groups.at(0).items;
  REQUIRE(items.size() == 3);
  CHECK(ast::expand(items[0]) == std::vector<std::string>{"7"});
  CHECK(ast::expand(items[1]) == std::vector<std::string>{"x8", "x9", "x10", "x11"});
  CHECK(ast::expand(items[2]) == std::vector<std::string>{"p08", "p09", "p10"});
}

TEST_CASE("every diagnostic of diagnostics/<case>.input is diagnostics/<case>.expect",
          "[dsl][parser][diagnostics]") {
  // Each case is parsed with parse_file, as the command line does, includes and all; the expected
  // text is what() of the error (file:line:column: error: message, the source line, a caret).
  rmdp::test::check_golden_files(fs::path(RMDP_SOURCE_DIR) / "tests/2_front_end/dsl/diagnostics",
                                 [](const fs::path& input) {
                                   try {
                                     parse_file(input);
                                   } catch (const rmdp::Error& e) {
                                     return std::string(e.what()) + "\n";
                                   }
                                   return std::string("no error\n");
                                 });
}

TEST_CASE("UTF-8 is fine in comments, strings and Prolog", "[dsl][parser]") {
  CHECK(
      parse_text("// \xC3\xA9t\xC3\xA9\ninclude \"d\xC3\xA9.rmdp\"; goal {| \xC3\xA9 |};", "t.rmdp")
          .items.size() == 2);
}

TEST_CASE("a syntax error carries its location and bare message", "[dsl][parser]") {
  try {
    parse_text("domain d;\n  type ;", "t.rmdp");
    FAIL("no error");
  } catch (const SyntaxError& e) {
    CHECK(e.location() == ast::SourceLocation{"t.rmdp", 2, 8});
    CHECK(e.message() == "expected a type name");
    const rmdp::Error& base = e;
    CHECK(std::string(base.what()) ==
          "t.rmdp:2:8: error: expected a type name\n    type ;\n         ^");
  }
}

TEST_CASE("parse_file splices includes and loads facts and kb files", "[dsl][parser]") {
  const TempDir dir;
  const fs::path main = dir.write("main.rmdp",
                                  "domain d; // main\n"
                                  "include \"parts/types.rmdp\";\n"
                                  "facts include \"parts/facts.txt\";\n"
                                  "kb include \"kb.pl\";\n"
                                  "horizon 3;\n");
  dir.write("parts/types.rmdp", "type block;\ninclude \"more.rmdp\";\n");
  dir.write("parts/more.rmdp", "/* nested */ type table;\n");
  const std::string facts_text = "// facts\non(a, b);\n  clear(a);\n";
  dir.write("parts/facts.txt", facts_text);
  const std::string kb_text = "above(X, Y) :- on(X, Y).\n";
  dir.write("kb.pl", kb_text);

  const ast::File file = parse_file(main);
  const std::string m = main.string();
  const std::string types = (dir.path() / "parts/types.rmdp").string();
  const std::string more = (dir.path() / "parts/more.rmdp").string();
  const std::string facts_file = (dir.path() / "parts/facts.txt").string();
  const std::string kb_file = (dir.path() / "kb.pl").string();
  CHECK(file.path == m);
  REQUIRE(file.items.size() == 6);
  CHECK(item<ast::Domain>(file, 0).location == ast::SourceLocation{m, 1, 1});
  CHECK(item<ast::TypeDecl>(file, 1).name == ast::Identifier{"block", {types, 1, 6}});
  CHECK(item<ast::TypeDecl>(file, 2).name == ast::Identifier{"table", {more, 1, 19}});

  const auto& facts = item<ast::Facts>(file, 3);
  CHECK(facts.location == ast::SourceLocation{m, 3, 1});
  REQUIRE(facts.include);
  CHECK(facts.include->path == "parts/facts.txt");
  CHECK(facts.include->resolved_path == fs::weakly_canonical(facts_file).string());
  CHECK(facts.include->content == ast::SourceText{facts_text, {facts_file, 1, 1}});
  REQUIRE(facts.atoms.size() == 2);
  CHECK(facts.atoms[0] == ast::GroundAtom{{facts_file, 2, 1},
                                          {"on", {facts_file, 2, 1}},
                                          {{"a", {facts_file, 2, 4}}, {"b", {facts_file, 2, 7}}}});
  CHECK(facts.atoms[1].location == ast::SourceLocation{facts_file, 3, 3});

  const auto& kb = item<ast::KnowledgeBase>(file, 4);
  REQUIRE(kb.include);
  CHECK(kb.include->resolved_path == fs::weakly_canonical(kb_file).string());
  CHECK(kb.code == ast::SourceText{kb_text, {kb_file, 1, 1}});
  CHECK(kb.include->content == kb.code);

  CHECK(item<ast::Horizon>(file, 5).value == 3);
}

// The include problems reported at the include are cases of diagnostics/.
TEST_CASE("parse_file splices a file included twice and refuses an unreadable top-level file",
          "[dsl][parser]") {
  const TempDir dir;
  const std::string canonical = fs::weakly_canonical(dir.path()).string();

  SECTION("a file included twice without a cycle is spliced twice") {
    const fs::path main = dir.write("main.rmdp", "include \"t.rmdp\"; include \"t.rmdp\";");
    dir.write("t.rmdp", "type t;");
    CHECK(parse_file(main).items.size() == 2);
  }
  SECTION("an unreadable top-level file is an rmdp::Error") {
    const fs::path nothing = dir.path() / "nothing.rmdp";
    try {
      parse_file(nothing);
      FAIL("no error");
    } catch (const SyntaxError&) {
      FAIL("a SyntaxError");
    } catch (const rmdp::Error& e) {
      CHECK(std::string(e.what()) == "cannot open file \"" + nothing.string() + "\" (resolved to " +
                                         (canonical + "/nothing.rmdp") + ")");
    }
  }
}

TEST_CASE("parse_file reads only regular files, and no more than the limits",
          "[dsl][parser][limits]") {
  const TempDir dir;
  const std::string d = dir.path().string();
  const std::string canonical = fs::weakly_canonical(dir.path()).string();

  SECTION("a device or a FIFO as the domain file is refused without reading it") {
    for (const char* device : {"/dev/zero", "/dev/urandom"}) {
      try {
        parse_file(device);
        FAIL("no error");
      } catch (const rmdp::Error& e) {
        CHECK(std::string(e.what()) == std::string("file \"") + device + "\" (resolved to " +
                                           device + ") is not a regular file");
      }
    }
    const fs::path fifo = dir.path() / "fifo.rmdp";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);  // nobody writes: a blocking open would hang
    CHECK_THROWS_WITH(parse_file(fifo), Catch::Contains("is not a regular file"));
  }
  SECTION("an include of a FIFO or a device is refused at the include") {
    // Includes of /dev/zero and of a folder are cases of diagnostics/.
    const fs::path fifo = dir.path() / "fifo.pl";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const fs::path main = dir.write("main.rmdp", "kb include \"fifo.pl\";\n");
    CHECK(error_of([&] { parse_file(main); }) ==
          d + "/main.rmdp:1:12: error: included file \"fifo.pl\" (resolved to " + canonical +
              "/fifo.pl) is not a regular file\n  kb include \"fifo.pl\";\n             ^");
    dir.write("main.rmdp", "facts include \"/dev/urandom\";\n");
    CHECK_THAT(error_of([&] { parse_file(main); }),
               Catch::StartsWith(d + "/main.rmdp:1:15: error: included file \"/dev/urandom\"") &&
                   Catch::Contains("is not a regular file"));
  }
  SECTION("files larger than 64 MiB in total are refused before they are read") {
    // A sparse file: its size counts, nothing is stored or read.
    const fs::path big = dir.path() / "big.pl";
    std::ofstream(big).close();
    fs::resize_file(big, (std::uint64_t{64} << 20) + 1);
    try {
      parse_file(big);
      FAIL("no error");
    } catch (const rmdp::Error& e) {
      CHECK_THAT(e.what(), Catch::EndsWith("is larger than 64 MiB"));
    }
    const fs::path main = dir.write("main.rmdp", "domain d;\nkb include \"big.pl\";\n");
    CHECK_THAT(error_of([&] { parse_file(main); }),
               Catch::StartsWith(d + "/main.rmdp:2:12: error: included file \"big.pl\"") &&
                   Catch::Contains("would make the files read exceed 64 MiB in total"));
    // The budget is shared: two files of 40 bytes exceed a budget of 64 bytes.
    dir.write("a.pl", std::string(40, '%'));
    dir.write("main.rmdp", "kb include \"a.pl\";\nkb include \"a.pl\";\n");
    ParseLimits limits;
    limits.max_total_bytes = 100;
    CHECK_THAT(error_of([&] { parse_file(main, limits); }),
               Catch::StartsWith(d + "/main.rmdp:2:12: error: included file \"a.pl\"") &&
                   Catch::Contains("exceed 100 bytes in total"));
    limits.max_total_bytes = 200;
    CHECK(parse_file(main, limits).items.size() == 2);
  }
  SECTION("a deep include chain stops at depth 64") {
    for (int i = 0; i < 1000; ++i) {
      dir.write("f" + std::to_string(i) + ".rmdp",
                "include \"f" + std::to_string(i + 1) + ".rmdp\";\n");
    }
    dir.write("f1000.rmdp", "domain d;\n");
    const std::string message = error_of([&] { parse_file(dir.path() / "f0.rmdp"); });
    CHECK(message == d + "/f64.rmdp:1:9: error: includes nested more than 64 deep (from " + d +
                         "/f0.rmdp)\n  include \"f65.rmdp\";\n          ^");
    ParseLimits limits;
    limits.max_include_depth = 1000;
    CHECK(parse_file(dir.path() / "f0.rmdp", limits).items.size() == 1);  // no crash either
  }
  SECTION("an include bomb stops after 1,000 included files") {
    // 40 files, each including the next twice: 2^40 inclusions without the limit.
    for (int i = 0; i < 40; ++i) {
      const std::string next = "b" + std::to_string(i + 1) + ".rmdp";
      dir.write("b" + std::to_string(i) + ".rmdp",
                "include \"" + next + "\";\ninclude \"" + next + "\";\n");
    }
    dir.write("b40.rmdp", "type t;\n");
    const std::string message = error_of([&] { parse_file(dir.path() / "b0.rmdp"); });
    CHECK_THAT(message, Catch::Contains(": error: more than 1000 included files (each include "
                                        "counts, also of a file already included)"));
    ParseLimits limits;
    limits.max_includes = 6;  // b0 -> b1 (x2) -> b2 (x2 each): 2 + 4 = 6 files below b0
    dir.write("b2.rmdp", "type t;\n");
    CHECK(parse_file(dir.path() / "b0.rmdp", limits).items.size() == 4);
    limits.max_includes = 5;
    CHECK_THAT(error_of([&] { parse_file(dir.path() / "b0.rmdp", limits); }),
               Catch::StartsWith(d + "/b1.rmdp:2:9: error: more than 5 included files"));
  }
}

TEST_CASE("a range holds at most 1,000,000 constants", "[dsl][parser][limits]") {
  // Ranges above the limit are cases of diagnostics/.
  const ast::File file = parse_text("constants { c1..c1000000 : n; }", "t.rmdp");
  CHECK(ast::expand(item<ast::Constants>(file, 0).groups[0].items[0]).size() == 1'000'000);
}

TEST_CASE("deep nesting in DSL syntax is a syntax error, not a deep recursion",
          "[dsl][parser][limits]") {
  // The grammar has no recursive rule: an atom's arguments are flat, so `f(f(f(...` fails at the
  // second `(` whatever the depth.
  std::string deep = "domain d;\nfluent f(";
  for (int i = 0; i < 1'000'000; ++i) deep += "f(";
  CHECK_THAT(text_error(deep), Catch::StartsWith("t.rmdp:2:11: error: expected ',' or ')'"));
  std::string atoms = "domain d;\ninitial { 1: ";
  for (int i = 0; i < 1'000'000; ++i) atoms += "(";
  CHECK_THAT(text_error(atoms), Catch::StartsWith("t.rmdp:2:14: error: expected ',' or ';'"));
}

TEST_CASE("nested effects parse into the effect trees of an outcome", "[dsl][parser][effects]") {
  const ast::File file = parse_text(R"(action move(X: cell, Y: cell) {
  outcome 1 {
    add at(Y); del at(X);
    reward -1;
    when {| wet(X) |} { del dry(X); }
    forall (B: box, C: cell) { when {| on(B, X) |} { del on(B, X); add on(B, Y); } }
    probabilistic { 0.25 { add slipped; } 0.5 { reward -2; } }
    add moved;
  }
})",
                                    "e.rmdp");
  const auto& action = item<ast::Action>(file, 0);
  REQUIRE(action.outcomes.size() == 1);
  const ast::Outcome& o = action.outcomes[0];
  // The direct add and del lines stay flat, the other statements in source order.
  REQUIRE(o.add.size() == 2);
  CHECK(o.add[0].predicate.name == "at");
  CHECK(o.add[1].predicate.name == "moved");
  REQUIRE(o.del.size() == 1);
  REQUIRE(o.effects.size() == 4);

  const auto& reward = std::get<ast::RewardEffect>(o.effects[0].node);
  CHECK(reward.location == ast::SourceLocation{"e.rmdp", 4, 5});
  CHECK(reward.value.value == -1.0);
  CHECK(reward.value.spelling == "-1");

  const auto& when = std::get<ast::WhenEffect>(o.effects[1].node);
  CHECK(when.location == ast::SourceLocation{"e.rmdp", 5, 5});
  CHECK(when.condition.text == " wet(X) ");
  CHECK(when.condition.start == ast::SourceLocation{"e.rmdp", 5, 12});
  REQUIRE(when.effects.size() == 1);
  const auto& del = std::get<ast::DelEffect>(when.effects[0].node);
  CHECK(del.location == ast::SourceLocation{"e.rmdp", 5, 25});
  REQUIRE(del.atoms.size() == 1);
  CHECK(del.atoms[0].predicate.name == "dry");
  CHECK(del.atoms[0].arguments.at(0).is_variable());

  const auto& forall = std::get<ast::ForallEffect>(o.effects[2].node);
  CHECK(forall.location == ast::SourceLocation{"e.rmdp", 6, 5});
  REQUIRE(forall.variables.size() == 2);
  CHECK(forall.variables[0].variable.name == "B");
  CHECK(forall.variables[0].type.name == "box");
  CHECK(forall.variables[1].variable.name == "C");
  REQUIRE(forall.effects.size() == 1);
  const auto& inner = std::get<ast::WhenEffect>(forall.effects[0].node);
  CHECK(inner.condition.text == " on(B, X) ");
  REQUIRE(inner.effects.size() == 2);
  CHECK(std::holds_alternative<ast::DelEffect>(inner.effects[0].node));
  const auto& add = std::get<ast::AddEffect>(inner.effects[1].node);
  CHECK(add.atoms.at(0).arguments.at(1).text == "Y");

  const auto& prob = std::get<ast::ProbabilisticEffect>(o.effects[3].node);
  CHECK(prob.location == ast::SourceLocation{"e.rmdp", 7, 5});
  REQUIRE(prob.branches.size() == 2);
  CHECK(prob.branches[0].probability.spelling == "0.25");
  CHECK(prob.branches[0].location == ast::SourceLocation{"e.rmdp", 7, 21});
  REQUIRE(prob.branches[0].effects.size() == 1);
  CHECK(std::get<ast::AddEffect>(prob.branches[0].effects[0].node).atoms.at(0).predicate.name ==
        "slipped");
  CHECK(prob.branches[1].probability.value == 0.5);
  CHECK(std::get<ast::RewardEffect>(prob.branches[1].effects.at(0).node).value.value == -2.0);
}

TEST_CASE("effect blocks may be empty and nest in any order", "[dsl][parser][effects]") {
  const ast::File file = parse_text(
      "action a { outcome 1 { when {| p |} { } probabilistic { 1 { forall (X: t) "
      "{ probabilistic { 0.5 { when {| q(X) |} { add r(X); } } } } } } } }",
      "n.rmdp");
  const ast::Outcome& o = item<ast::Action>(file, 0).outcomes.at(0);
  REQUIRE(o.effects.size() == 2);
  CHECK(std::get<ast::WhenEffect>(o.effects[0].node).effects.empty());
  const auto& p = std::get<ast::ProbabilisticEffect>(o.effects[1].node);
  const auto& f = std::get<ast::ForallEffect>(p.branches.at(0).effects.at(0).node);
  const auto& q = std::get<ast::ProbabilisticEffect>(f.effects.at(0).node);
  const auto& w = std::get<ast::WhenEffect>(q.branches.at(0).effects.at(0).node);
  CHECK(std::get<ast::AddEffect>(w.effects.at(0).node).atoms.at(0).predicate.name == "r");
}

TEST_CASE("effects nest at most max_effect_nesting deep", "[dsl][parser][effects][limits]") {
  auto nested = [](std::size_t depth) {
    std::string text = "domain d;\naction a { outcome 1 {";
    for (std::size_t i = 0; i < depth; ++i) text += " when {| true |} {";
    text += " add p;";
    for (std::size_t i = 0; i < depth; ++i) text += " }";
    return text + " } }";
  };
  const ast::File ok = parse_text(nested(max_effect_nesting), "t.rmdp");
  CHECK(item<ast::Action>(ok, 1).outcomes.at(0).effects.size() == 1);
  // The 33rd `when` (after 22 bytes and 32 whens of 18 bytes) opens its block at its 18th byte.
  CHECK_THAT(text_error(nested(max_effect_nesting + 1)),
             Catch::StartsWith("t.rmdp:2:" + std::to_string(22 + 18 * 32 + 18) +
                               ": error: effects nested deeper than 32"));
  // A hostile depth fails the same way, without exhausting the stack.
  CHECK_THAT(text_error(nested(1'000'000)), Catch::Contains("effects nested deeper than 32"));
  std::string branches = "action a { outcome 1 {";
  for (int i = 0; i < 100'000; ++i) branches += " probabilistic { 1 {";
  CHECK_THAT(text_error(branches), Catch::Contains("error: effects nested deeper than 32"));
}
