// graphviz's dot as a program: graphs rendered whole in the format of their extension, or a
// clear error and no file.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/graphviz.hpp"
#include "study_folder.hpp"
#include "support/golden_files.hpp"

namespace fs = std::filesystem;
using rmdp::experiment::dot_format_of;
using rmdp::experiment::render_dot;

namespace {

bool dot_available() {
  return std::system("command -v dot > /dev/null 2>&1") == 0;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

const std::string graph = "digraph G {\n0 [label=\"σ1: inRoom(X) \\\"a\\\"\"];\n1;\n0->1 ;\n}\n";

}  // namespace

TEST_CASE("dot_format_of knows the formats dot renders", "[graphviz]") {
  CHECK(dot_format_of("g.svg") == "svg");
  CHECK(dot_format_of("a/g.PNG") == "png");
  CHECK(dot_format_of("g.pdf") == "pdf");
  CHECK(!dot_format_of("g.dot"));
  CHECK(!dot_format_of("g"));
  CHECK_THROWS_AS(render_dot(graph, "g.dot"), std::invalid_argument);
}

TEST_CASE("without dot the error names the program and the Debian package", "[graphviz]") {
  const fs::path dir = rmdp::test::scratch_folder("graphviz-missing");
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    render_dot(graph, dir / "g.svg", "rmdp-no-such-dot");
    FAIL("no error");
  } catch (const rmdp::experiment::MissingGraphviz& e) {
    CHECK_THAT(e.what(),
               Catch::Matchers::Contains(
                   "g.svg\": the program 'rmdp-no-such-dot' was not found in PATH; "
                   "rendering a graph needs graphviz (Debian: apt-get install graphviz)"));
  }
  try {
    render_dot(graph, dir / "g.svg", "false");
    FAIL("no error");
  } catch (const rmdp::Error& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("false failed (exit status 1)"));
  }
  CHECK(entries(dir) == 0);  // neither the picture nor the temporary input
}

TEST_CASE("dot renders SVG, PNG and PDF whole, and quotes its complaint", "[graphviz]") {
  if (!dot_available()) {
    WARN("dot (graphviz) is not installed: rendering is not tested");
    return;
  }
  const fs::path dir = rmdp::test::scratch_folder("graphviz");
  fs::remove_all(dir);
  fs::create_directories(dir);
  render_dot(graph, dir / "g.svg");
  render_dot(graph, dir / "g.png");
  render_dot(graph, dir / "g.pdf");
  const std::string svg = rmdp::test::read_golden(dir / "g.svg");
  CHECK_THAT(svg, Catch::Matchers::Contains("<svg"));
  CHECK_THAT(svg, Catch::Matchers::Contains("σ1: inRoom(X) &quot;a&quot;"));
  CHECK(rmdp::test::read_golden(dir / "g.png").substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(rmdp::test::read_golden(dir / "g.pdf").substr(0, 5) == "%PDF-");
  CHECK(entries(dir) == 3);

  try {
    render_dot("digraph { 0 -> }", dir / "bad.svg");
    FAIL("no error");
  } catch (const rmdp::Error& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("cannot render \""));
    CHECK_THAT(e.what(), Catch::Matchers::Contains("syntax error"));
  }
  CHECK(!fs::exists(dir / "bad.svg"));
  CHECK(entries(dir) == 3);
}
