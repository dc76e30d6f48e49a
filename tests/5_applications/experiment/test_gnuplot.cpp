// gnuplot as a program: string literals, its presence, figures written whole.

#include <catch2/catch.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/gnuplot.hpp"
#include "study_folder.hpp"
#include "support/golden_files.hpp"

namespace fs = std::filesystem;
using rmdp::experiment::draw_gnuplot_figure;
using rmdp::experiment::gnuplot_string;

TEST_CASE("gnuplot strings double their quotes and refuse newlines", "[gnuplot]") {
  CHECK(gnuplot_string("it's") == "'it''s'");
  CHECK(gnuplot_string("$(rm -rf)") == "'$(rm -rf)'");
  CHECK_THROWS_AS(gnuplot_string("a\nb"), std::invalid_argument);
}

TEST_CASE("gnuplot_available is false for a program that is not there", "[gnuplot]") {
  CHECK(!rmdp::experiment::gnuplot_available("rmdp-no-such-program"));
}

TEST_CASE("a figure is drawn whole, or an error names the script", "[gnuplot]") {
  const fs::path dir = rmdp::test::scratch_folder("gnuplot");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path good = dir / "good.gp", bad = dir / "bad.gp";
  rmdp::test::StudyFolder::write_text(
      good, "set terminal svg\nif (exists(\"output\")) set output output\nplot x\n");
  rmdp::test::StudyFolder::write_text(bad, "set terminal svg\nplot no_such_function(x)\n");
  draw_gnuplot_figure("gnuplot", good, "svg", "", dir / "good.svg");
  CHECK(rmdp::test::read_golden(dir / "good.svg").find("<svg") != std::string::npos);
  try {
    draw_gnuplot_figure("gnuplot", bad, "svg", "", dir / "bad.svg");
    FAIL("no error");
  } catch (const rmdp::Error& e) {
    CHECK(std::string(e.what()).rfind("gnuplot failed on \"" + bad.string() + "\"", 0) == 0);
    // gnuplot's own words follow, rather than going to the terminal unexplained.
    CHECK(std::string(e.what()).find("no_such_function") != std::string::npos);
  }
  CHECK_THROWS_AS(draw_gnuplot_figure("rmdp-no-such-gnuplot", good, "svg", "", dir / "x.svg"),
                  rmdp::experiment::MissingGnuplot);
  CHECK(!fs::exists(dir / "bad.svg"));
  CHECK(!fs::exists(dir / "x.svg"));
  for (const auto& entry : fs::directory_iterator(dir))
    CHECK(entry.path().filename().string().find(".rmdp.tmp-") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a PDF figure carries no time stamp: the same script gives the same file", "[gnuplot]") {
  const fs::path dir = rmdp::test::scratch_folder("gnuplot-pdf");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path script = dir / "figure.gp";
  rmdp::test::StudyFolder::write_text(script, "set terminal pdfcairo size 3in,2in\nplot x\n");
  draw_gnuplot_figure("gnuplot", script, "pdf", "", dir / "figure.pdf");
  const std::string pdf = rmdp::test::read_golden(dir / "figure.pdf");
  CHECK(pdf.substr(0, 5) == "%PDF-");
  CHECK(pdf.find("/CreationDate (D:19700101000000") != std::string::npos);
  fs::remove_all(dir);
}
