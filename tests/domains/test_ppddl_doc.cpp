// Keeps docs/ppddl.md honest: every ```pddl block of the page is an excerpt of a shipped PPDDL
// file (domains/ppddl/), found there verbatim, so that the page cannot show a domain that differs
// from the one the tests compile. (Its console blocks run in docs.run.ppddl.)

#include <catch2/catch.hpp>

#include <cstddef>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace fs = std::filesystem;
using rmdp::test::read_text;

namespace {

struct Block {
  std::size_t line = 0;
  std::string text;
};

/// The ```pddl blocks of a Markdown text, each with the line of its opening fence.
std::vector<Block> pddl_blocks(const std::string& markdown) {
  std::vector<Block> blocks;
  std::istringstream in(markdown);
  std::string line;
  std::size_t number = 0;
  bool inside = false, wanted = false;
  Block current;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(' ');
    const bool fence = first != std::string::npos && line.compare(first, 3, "```") == 0;
    if (!inside && fence) {
      inside = true;
      wanted = line.substr(first + 3) == "pddl";
      current = Block{number, ""};
    } else if (inside && fence) {
      if (wanted) blocks.push_back(current);
      inside = false;
    } else if (inside) {
      current.text += line + '\n';
    }
  }
  CHECK_FALSE(inside);
  return blocks;
}

}  // namespace

TEST_CASE("docs/ppddl.md: every pddl block is found verbatim in a shipped file") {
  const fs::path root{RMDP_SOURCE_DIR};
  std::vector<std::string> shipped;
  for (const auto& entry : fs::recursive_directory_iterator(root / "domains" / "ppddl"))
    if (entry.is_regular_file() && entry.path().extension() == ".pddl")
      shipped.push_back(read_text(entry.path()));
  REQUIRE(shipped.size() >= 9);
  const auto blocks = pddl_blocks(read_text(root / "docs" / "ppddl.md"));
  CHECK(blocks.size() >= 3);
  for (const Block& b : blocks) {
    INFO("docs/ppddl.md:" << b.line << ":\n" << b.text);
    bool found = false;
    for (const std::string& file : shipped) found = found || file.find(b.text) != std::string::npos;
    CHECK(found);
  }
}
