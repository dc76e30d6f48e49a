// A study's output folder read back: finished runs, missing runs, foreign folders, damaged files.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/stored_study.hpp"
#include "study_folder.hpp"

namespace fs = std::filesystem;
using rmdp::test::episode;
using rmdp::test::FolderRun;
using rmdp::test::StudyFolder;

namespace {

StudyFolder two_runs() {
  StudyFolder s;
  s.name = "small";
  s.tasks = {{"grid", {{"goal", "4"}}}, {"grid", {{"goal", "12"}}}};
  s.parts = {{"sarsa", "sarsa", {"epsilon"}, std::nullopt}};
  FolderRun a;
  a.id = "aaaa000000000001";
  a.part = "sarsa";
  a.task = 1;
  a.run = 0;
  a.seed = 18446744073709551615ull;  // above 2^63: only a string keeps every digit
  a.swept = {{"epsilon", "0.1"}};
  a.optimal_value = 2.5;
  a.episodes = {episode(0, 1.0, 2.0), episode(1, 0.5, 1.0)};
  a.episodes[1].concrete_value = 0.25;
  FolderRun b = a;
  b.id = "aaaa000000000002";
  b.run = 1;
  b.seed = 7;
  b.written = false;
  s.runs = {a, b};
  return s;
}

std::string message_of(const fs::path& dir) {
  try {
    rmdp::experiment::load_stored_study(dir);
  } catch (const rmdp::Error& e) {
    return e.what();
  }
  return "(no error)";
}

void replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  StudyFolder::write_text(file, text);
}

}  // namespace

TEST_CASE("a stored study lists its finished runs with their episodes", "[stored_study]") {
  const fs::path dir = rmdp::test::scratch_folder("stored-read");
  two_runs().write(dir);
  fs::create_directories(dir / "runs" / "ffff000000000000");  // not the study's
  fs::create_directories(dir / "runs" / ".tmp-aaaa-123-0");   // being published
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  CHECK(study.name == "small");
  REQUIRE(study.tasks.size() == 2);
  CHECK(study.tasks[1].parameters == rmdp::experiment::Assignments{{"goal", "12"}});
  REQUIRE(study.parts.size() == 1);
  CHECK(study.parts[0].swept == std::vector<std::string>{"epsilon"});
  REQUIRE(study.runs.size() == 1);
  const rmdp::experiment::StoredRun& r = study.runs[0];
  CHECK(r.id == "aaaa000000000001");
  CHECK(r.part == "sarsa");
  CHECK(r.algorithm == rmdp::experiment::Algorithm::sarsa);
  CHECK(r.task == 1);
  CHECK(r.domain == "grid");
  CHECK(r.seed == 18446744073709551615ull);
  CHECK(r.swept == rmdp::experiment::Assignments{{"epsilon", "0.1"}});
  CHECK(r.optimal_value == 2.5);
  CHECK(r.num_states == 4);
  CHECK(r.folder == dir / "runs" / "aaaa000000000001");
  REQUIRE(r.episodes.size() == 2);
  CHECK(r.episodes[0].discounted_return == 1.0);
  CHECK(r.episodes[1].total_reward == 1.0);
  CHECK(r.episodes[1].steps == 11);
  CHECK(std::isnan(r.episodes[0].concrete_value));
  CHECK(r.episodes[1].concrete_value == 0.25);
  REQUIRE(study.missing.size() == 1);
  CHECK(study.missing[0].id == "aaaa000000000002");
  CHECK(study.missing[0].run == 1);
  CHECK(study.ignored_folders == 1);
  fs::remove_all(dir);
}

TEST_CASE("past policies are read back with their numbers", "[stored_study]") {
  const fs::path dir = rmdp::test::scratch_folder("stored-past");
  StudyFolder s = two_runs();
  s.runs[0].episodes = {episode(0, 1.0, 1.0, rmdp::agents::PolicyKind::past, 2),
                        episode(1, 1.0, 1.0, rmdp::agents::PolicyKind::abstract)};
  s.write(dir);
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  REQUIRE(study.runs.size() == 1);
  CHECK(study.runs[0].episodes[0].policy == rmdp::agents::PolicyKind::past);
  CHECK(study.runs[0].episodes[0].past_index == 2);
  CHECK(study.runs[0].episodes[1].policy == rmdp::agents::PolicyKind::abstract);
  fs::remove_all(dir);
}

TEST_CASE("a study folder of the previous record formats is still read", "[stored_study]") {
  const fs::path dir = rmdp::test::scratch_folder("stored-previous");
  two_runs().write(dir);
  const fs::path run_json = dir / "runs" / "aaaa000000000001" / "run.json";
  // Before "format_version", the version was part of the name and there was no other key.
  replace_in(dir / "study.json", "\"format\": \"rmdp-study\",\n  \"format_version\": 2",
             "\"format\": \"rmdp-study/1\"");
  replace_in(run_json, "\"format\": \"rmdp-run\",\n  \"format_version\": 2",
             "\"format\": \"rmdp-run/1\"");
  const rmdp::experiment::StoredStudy study = rmdp::experiment::load_stored_study(dir);
  REQUIRE(study.runs.size() == 1);
  CHECK(study.runs[0].id == "aaaa000000000001");
  CHECK(study.runs[0].episodes.size() == 2);
  fs::remove_all(dir);
}

TEST_CASE("a damaged episodes.csv is named with its line", "[stored_study]") {
  const fs::path dir = rmdp::test::scratch_folder("stored-csv");
  const fs::path csv = dir / "runs" / "aaaa000000000001" / "episodes.csv";
  const std::string name = csv.string();

  two_runs().write(dir);
  replace_in(csv, ",concrete,,11,", ",concrete,,x1,");
  CHECK(message_of(dir) == name + ":3: steps: expected a non-negative integer, got \"x1\"");

  two_runs().write(dir);
  replace_in(csv, ",concrete,", ",sideways,");
  CHECK(message_of(dir) ==
        name + ":2: policy: expected concrete, abstract or pastN, got \"sideways\"");

  two_runs().write(dir);
  replace_in(csv, "run,seed", "run,sed");
  CHECK(message_of(dir).rfind(name + ":1: expected the header", 0) == 0);

  two_runs().write(dir);
  replace_in(csv, ",1,0,", ",1,");  // goal and truncated fused: one field short
  CHECK(message_of(dir) == name + ":2: expected 15 fields, got 14");

  two_runs().write(dir);
  replace_in(csv, "0,18446744073709551615,1,", "0,18446744073709551615,5,");
  CHECK(message_of(dir) == name + ":3: episode: expected 1, got 5");

  two_runs().write(dir);
  replace_in(csv, "0,18446744073709551615,0,", "0,18446744073709551614,0,");
  CHECK(message_of(dir) ==
        name + ":2: seed: expected 18446744073709551615 (run.json), got 18446744073709551614");
  fs::remove_all(dir);
}

TEST_CASE("damaged JSON files are named", "[stored_study]") {
  const fs::path dir = rmdp::test::scratch_folder("stored-json");
  const fs::path run_json = dir / "runs" / "aaaa000000000001" / "run.json";

  two_runs().write(dir);
  StudyFolder::write_text(run_json, "{\n  \"format\": \"rmdp-run\",\n  \"id\": }\n");
  const std::string syntax = message_of(dir);
  CHECK(syntax.rfind(run_json.string() + ": not valid JSON", 0) == 0);
  CHECK(syntax.find("line 3") != std::string::npos);

  two_runs().write(dir);
  replace_in(run_json, "\"part\": \"sarsa\"", "\"part\": \"other\"");
  CHECK(message_of(dir) == run_json.string() + ": \"part\" differs from study.json's");

  two_runs().write(dir);
  replace_in(run_json, "\"seed\": \"18446744073709551615\"", "\"seed\": 18446744073709551615");
  CHECK(message_of(dir) == run_json.string() + ": \"seed\" must be a string");

  two_runs().write(dir);
  replace_in(dir / "study.json", "\"rmdp-study\"", "\"rmdp-study/9\"");
  CHECK(message_of(dir) == (dir / "study.json").string() +
                               ": \"format\" must be \"rmdp-study\", got \"rmdp-study/9\"");

  two_runs().write(dir);
  replace_in(dir / "study.json", "\"format_version\": 2", "\"format_version\": 3");
  CHECK(message_of(dir) == (dir / "study.json").string() +
                               ": \"format_version\" 3 is newer than this build reads (up to 2)");

  two_runs().write(dir);
  replace_in(run_json, "\"format_version\": 2,", "");
  CHECK(message_of(dir) == run_json.string() + ": there is no \"format_version\"");

  two_runs().write(dir);
  replace_in(dir / "study.json", "\"part\": \"sarsa\"", "\"part\": \"nope\"");
  CHECK(message_of(dir) == (dir / "study.json").string() + ": runs[0].part \"nope\" is not a part");

  fs::remove_all(dir);
  CHECK(message_of(dir) ==
        "\"" + dir.string() + "\" is not a study's output folder: it has no study.json");
}
