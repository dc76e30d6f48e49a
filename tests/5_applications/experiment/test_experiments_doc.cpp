// Keeps docs/experiments.md honest: the complete example of "The experiment file" (its first
// ```toml block), saved where the text says (experiments/ of a checkout, beside domains/), expands
// into the number of runs and stages the text states.

#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"
#include "rmdp/5_applications/experiment/study_runner.hpp"
#include "study_fixture.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = RMDP_SOURCE_DIR;

/// The text of the section `heading` ("## ..." up to the next "## ").
std::string section(const std::string& markdown, const std::string& heading) {
  const std::size_t begin = markdown.find("\n" + heading + "\n");
  REQUIRE(begin != std::string::npos);
  const std::size_t end = markdown.find("\n## ", begin + heading.size() + 1);
  return markdown.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

/// The lines between the first ```toml fence of `text` and its closing fence.
std::string first_toml_block(const std::string& text) {
  const std::size_t fence = text.find("\n```toml\n");
  REQUIRE(fence != std::string::npos);
  const std::size_t begin = fence + 9;
  const std::size_t end = text.find("\n```\n", begin);
  REQUIRE(end != std::string::npos);
  return text.substr(begin, end - begin + 1);
}

std::size_t stated(const std::string& text, const std::string& pattern) {
  std::smatch match;
  INFO("the section must state " << pattern);
  REQUIRE(std::regex_search(text, match, std::regex(pattern)));
  return std::stoul(match[1].str());
}

}  // namespace

TEST_CASE("the experiment file of docs/experiments.md expands as the text says",
          "[experiment][experiment_file][docs]") {
  const std::string doc =
      section(rmdp::test::read_text(source_dir / "docs/experiments.md"), "## The experiment file");
  const std::string example = first_toml_block(doc);
  const std::size_t runs = stated(doc, R"(expands into \*\*(\d+) runs\*\*)");
  const std::size_t stages = stated(doc, R"(in \*\*(\d+) stages\*\*)");
  REQUIRE(doc.find("saved as `experiments/navigation_small.toml` at the top of a checkout") !=
          std::string::npos);

  // A checkout's layout in a temporary folder: the example in experiments/, the domains beside.
  rmdp::test::TempFolder checkout;
  fs::create_directories(checkout.path() / "domains");
  for (const fs::directory_entry& entry : fs::directory_iterator(source_dir / "domains"))
    if (entry.is_regular_file())
      fs::copy_file(entry.path(), checkout.path() / "domains" / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
  const fs::path file = checkout.write("experiments/navigation_small.toml", example);

  const rmdp::experiment::Study study = rmdp::experiment::read_experiment_file(file);
  CHECK(study.runs.size() == runs);
  CHECK(study.num_stages() == stages);
  CHECK(study.name == "navigation_small");
  REQUIRE_FALSE(study.tasks.empty());
  // The domain it names is the checkout's own (hashed from the copy).
  CHECK(study.tasks[0].domain_sha256 ==
        rmdp::test::sha256_hex(rmdp::test::read_text(source_dir / "domains/navigation.rmdp")));
}

TEST_CASE("the experiment file of docs/experiments.md runs, cut down to one short run per task",
          "[experiment][study][docs]") {
  const std::string doc =
      section(rmdp::test::read_text(source_dir / "docs/experiments.md"), "## The experiment file");
  rmdp::test::TempFolder checkout;
  fs::create_directories(checkout.path() / "domains");
  for (const fs::directory_entry& entry : fs::directory_iterator(source_dir / "domains"))
    if (entry.is_regular_file())
      fs::copy_file(entry.path(), checkout.path() / "domains" / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
  // The domain's knowledge base, which it includes from ../kb/.
  fs::copy(source_dir / "kb", checkout.path() / "kb", fs::copy_options::recursive);
  const fs::path file = checkout.write("experiments/navigation_small.toml", first_toml_block(doc));
  const rmdp::experiment::Study study = rmdp::experiment::read_experiment_file(
      file, {{"experiment.runs", "1"}, {"experiment.episodes", "20"}});

  rmdp::experiment::StudyRunSettings settings;
  settings.out = checkout.path() / "results";
  settings.jobs = 2;
  const std::atomic<bool> stop{false};
  const rmdp::experiment::StudyRunOutcome outcome =
      rmdp::experiment::run_study(study, settings, stop);
  CHECK(outcome.finished_now == study.runs.size());
  CHECK(outcome.remaining == 0);
  const rmdp::experiment::StoredStudy stored = rmdp::experiment::load_stored_study(settings.out);
  CHECK(stored.missing.empty());
  REQUIRE(stored.runs.size() == study.runs.size());
  for (const rmdp::experiment::StoredRun& run : stored.runs) {
    CHECK(run.episodes.size() == 20);
    CHECK(run.optimal_value.has_value());  // eval_every = 50 from [defaults]
  }
}
