// Keeps docs/dsl.md honest: every ```rmdp block of the reference must parse, and the ```ebnf block
// must define exactly the grammar rules of the DSL (v1) that the parser implements.
#include <catch2/catch.hpp>

#include <cstddef>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "rmdp/2_front_end/dsl/ast.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

using namespace rmdp::dsl;

namespace {

const std::string doc_name = "docs/dsl.md";

// A fenced code block of the Markdown file: its info string ("rmdp", "ebnf", ...), the 1-based line
// of its opening fence and its text (the lines between the fences, each ending in '\n').
struct Block {
  std::string tag;
  std::size_t line = 0;
  std::string text;
};

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::string read_doc() {
  const std::string path = std::string(RMDP_SOURCE_DIR) + "/" + doc_name;
  std::ifstream in(path, std::ios::binary);
  INFO("reading " << path);
  REQUIRE(in.good());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The fenced blocks of a Markdown text (fences: lines starting with ``` after optional blanks).
// An unterminated block is a test failure.
std::vector<Block> fenced_blocks(const std::string& markdown) {
  std::vector<Block> blocks;
  std::istringstream in(markdown);
  std::string line;
  std::size_t number = 0;
  bool inside = false;
  Block current;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (!inside) {
      if (t.rfind("```", 0) == 0) {
        current = Block{trim(t.substr(3)), number, ""};
        inside = true;
      }
    } else if (t == "```") {
      blocks.push_back(current);
      inside = false;
    } else {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      current.text += line;
      current.text += '\n';
    }
  }
  INFO("the block opened at " << doc_name << ":" << current.line << " is not closed");
  CHECK_FALSE(inside);
  return blocks;
}

std::vector<Block> blocks_tagged(const std::vector<Block>& blocks, const std::string& tag) {
  std::vector<Block> selected;
  for (const Block& b : blocks)
    if (b.tag == tag) selected.push_back(b);
  return selected;
}

// The nested effect statements of a block ("effect when", ...), recursively.
void note_effects(const std::vector<ast::Effect>& effects, std::set<std::string>& seen) {
  for (const ast::Effect& e : effects) {
    if (std::holds_alternative<ast::AddEffect>(e.node)) seen.insert("effect add");
    if (std::holds_alternative<ast::DelEffect>(e.node)) seen.insert("effect del");
    if (std::holds_alternative<ast::RewardEffect>(e.node)) seen.insert("effect reward");
    if (const auto* w = std::get_if<ast::WhenEffect>(&e.node)) {
      seen.insert("effect when");
      note_effects(w->effects, seen);
    }
    if (const auto* f = std::get_if<ast::ForallEffect>(&e.node)) {
      seen.insert("effect forall");
      note_effects(f->effects, seen);
    }
    if (const auto* p = std::get_if<ast::ProbabilisticEffect>(&e.node)) {
      seen.insert("effect probabilistic");
      for (const auto& b : p->branches) note_effects(b.effects, seen);
    }
  }
}

// What the rmdp blocks demonstrate, to check that every construct has a parsed example.
void note_features(const ast::File& file, std::set<std::string>& seen) {
  for (const ast::Item& item : file.items) {
    std::visit(
        [&](const auto& node) {
          using T = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<T, ast::Domain>) seen.insert("domain");
          if constexpr (std::is_same_v<T, ast::Include>) seen.insert("include");
          if constexpr (std::is_same_v<T, ast::TypeDecl>) {
            seen.insert("type");
            if (!node.supertypes.empty()) seen.insert("supertype");
            if (node.supertypes.size() > 1) seen.insert("several supertypes");
          }
          if constexpr (std::is_same_v<T, ast::Constants>) {
            seen.insert("constants");
            for (const auto& group : node.groups)
              for (const auto& c : group.items) {
                if (c.is_range()) seen.insert("range");
                if (c.last_count) seen.insert("count range");
              }
          }
          if constexpr (std::is_same_v<T, ast::PredicateDecl>)
            seen.insert(std::string("decl ") + ast::to_string(node.kind));
          if constexpr (std::is_same_v<T, ast::Observe>) seen.insert("observe");
          if constexpr (std::is_same_v<T, ast::Facts>)
            seen.insert(node.include ? "facts include" : "facts inline");
          if constexpr (std::is_same_v<T, ast::KnowledgeBase>)
            seen.insert(node.include ? "kb include" : "kb inline");
          if constexpr (std::is_same_v<T, ast::Constraint>) seen.insert("constraint");
          if constexpr (std::is_same_v<T, ast::Action>) {
            seen.insert(node.outcome_generator ? "action computed outcomes"
                                               : "action listed outcomes");
            if (node.precondition) seen.insert("pre");
            for (const auto& o : node.outcomes) note_effects(o.effects, seen);
          }
          if constexpr (std::is_same_v<T, ast::Reward>) {
            if (!node.action) seen.insert("reward when");
            if (node.action) seen.insert("reward on");
            if (node.action && !node.action->arguments.empty()) seen.insert("reward on pattern");
            if (node.action && node.condition) seen.insert("reward on when");
          }
          if constexpr (std::is_same_v<T, ast::Terminal>) seen.insert("terminal");
          if constexpr (std::is_same_v<T, ast::Goal>) seen.insert("goal");
          if constexpr (std::is_same_v<T, ast::Initial>) {
            seen.insert(node.uniform ? "initial uniform" : "initial listed");
            if (node.where) seen.insert("where");
          }
          if constexpr (std::is_same_v<T, ast::Discount>) seen.insert("discount");
          if constexpr (std::is_same_v<T, ast::Horizon>) seen.insert("horizon");
          if constexpr (std::is_same_v<T, ast::Parameter>) {
            seen.insert("parameter");
            if (node.type.name == "number") seen.insert("number parameter");
            if (node.type.name == "count") seen.insert("count parameter");
          }
          if constexpr (std::is_same_v<T, ast::Action>)
            for (const auto& o : node.outcomes)
              if (o.probability.is_parameter())
                seen.insert(o.probability.complement ? "probability 1 - parameter"
                                                     : "probability parameter");
          if constexpr (std::is_same_v<T, ast::Reward>)
            if (node.value.is_parameter()) seen.insert("reward parameter");
        },
        item);
  }
}

}  // namespace

TEST_CASE("every ```rmdp block of docs/dsl.md is a syntactically valid domain file", "[dsl][doc]") {
  const std::vector<Block> blocks = blocks_tagged(fenced_blocks(read_doc()), "rmdp");
  INFO("docs/dsl.md has " << blocks.size() << " ```rmdp blocks");
  CHECK(blocks.size() >= 15);

  std::set<std::string> seen;
  for (const Block& block : blocks) {
    const std::string name = doc_name + ":" + std::to_string(block.line);
    try {
      const ast::File file = parse_text(block.text, name);
      CHECK_FALSE(file.items.empty());
      note_features(file, seen);
    } catch (const SyntaxError& e) {
      // The block's text starts on the line after its opening fence.
      FAIL_CHECK("the ```rmdp block at " << name << " does not parse; the error is at line "
                                         << e.location().line << " of the block (" << doc_name
                                         << ":" << block.line + e.location().line << "):\n"
                                         << e.what());
    }
  }

  // Every construct of the reference has at least one parsed example.
  const std::set<std::string> constructs = {"domain",
                                            "include",
                                            "type",
                                            "supertype",
                                            "several supertypes",
                                            "constants",
                                            "range",
                                            "decl fluent",
                                            "decl derived",
                                            "decl static",
                                            "decl action",
                                            "observe",
                                            "facts inline",
                                            "facts include",
                                            "kb inline",
                                            "kb include",
                                            "constraint",
                                            "action listed outcomes",
                                            "action computed outcomes",
                                            "pre",
                                            "effect add",
                                            "effect del",
                                            "effect reward",
                                            "effect when",
                                            "effect forall",
                                            "effect probabilistic",
                                            "reward when",
                                            "reward on",
                                            "reward on pattern",
                                            "reward on when",
                                            "terminal",
                                            "goal",
                                            "initial uniform",
                                            "where",
                                            "initial listed",
                                            "discount",
                                            "horizon",
                                            "parameter",
                                            "number parameter",
                                            "count parameter",
                                            "count range",
                                            "probability parameter",
                                            "probability 1 - parameter",
                                            "reward parameter"};
  for (const std::string& construct : constructs) {
    INFO("no ```rmdp block of docs/dsl.md demonstrates: " << construct);
    CHECK(seen.count(construct) == 1);
  }
}

TEST_CASE("the ```ebnf block of docs/dsl.md defines exactly the rules of the DSL grammar",
          "[dsl][doc]") {
  const std::vector<Block> grammars = blocks_tagged(fenced_blocks(read_doc()), "ebnf");
  REQUIRE(grammars.size() == 1);

  const std::regex rule(R"(^([A-Za-z_][A-Za-z0-9_]*)[ \t]*=)");
  std::map<std::string, std::size_t> defined;  // rule name -> number of definitions
  std::istringstream in(grammars[0].text);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch match;
    if (std::regex_search(line, match, rule)) ++defined[match[1].str()];
  }

  const std::set<std::string> expected = {
      "file",      "item",           "domain",        "include",    "type",
      "constants", "constant_group", "constant_item", "predicates", "signature",
      "observe",   "facts",          "ground_atom",   "kb",         "constraint",
      "action",    "param",          "effects",       "outcome",    "effect",
      "branch",    "atom",           "term",          "reward",     "terminal",
      "goal",      "initial",        "discount",      "horizon",    "parameter",
      "amount"};
  std::set<std::string> names;
  for (const auto& [name, count] : defined) {
    names.insert(name);
    INFO("rule '" << name << "' is defined " << count << " times");
    CHECK(count == 1);
  }
  std::string missing, extra;
  for (const std::string& name : expected)
    if (names.count(name) == 0) missing += " " + name;
  for (const std::string& name : names)
    if (expected.count(name) == 0) extra += " " + name;
  INFO("grammar block at " << doc_name << ":" << grammars[0].line << "; rules missing:" << missing
                           << "; rules not in the parser's grammar:" << extra);
  CHECK(names == expected);
}
