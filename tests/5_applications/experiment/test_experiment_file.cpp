// Experiment files: expansion into runs (counts, order, seeds, ids), defaults, transfer within a
// file and from another experiment file, overrides, first_difference, and the golden diagnostics
// of bad files (diagnostics/<case>.toml -> <case>.expect).

#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/5_applications/experiment/experiment_file.hpp"
#include "rmdp/5_applications/experiment/study.hpp"
#include "study_fixture.hpp"
#include "support/golden_files.hpp"
#include "support/test_support.hpp"

using namespace rmdp;
using namespace rmdp::experiment;
using rmdp::test::StudyFixture;
using rmdp::test::two_parts;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> ids_of(const Study& study) {
  std::vector<std::string> ids;
  for (const RunSpec& run : study.runs) ids.push_back(run.id);
  return ids;
}

std::string expect_error(StudyFixture& f, const std::string& text,
                         const std::vector<ExperimentOverride>& overrides = {}) {
  try {
    f.read(text, overrides);
  } catch (const ExperimentFileError& e) {
    return e.what();
  }
  FAIL("no ExperimentFileError");
  return {};
}

}  // namespace

TEST_CASE("parts x grid points x tasks x runs, ordered by part, grid point, task, run",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const Study study = f.read(two_parts);
  CHECK(study.name == "demo");
  CHECK(study.seed == 7);
  REQUIRE(study.tasks.size() == 3);
  CHECK(study.tasks[1].parameters == Assignments{{"goal", "12"}});
  CHECK(study.tasks[2].index == 2);
  CHECK(study.tasks[0].domain_file == (f.folder.path() / "a.rmdp").lexically_normal());
  CHECK(study.tasks[0].domain_file_as_written == "a.rmdp");
  REQUIRE(study.parts.size() == 2);
  CHECK(study.parts[0].swept == std::vector<std::string>{"epsilon"});
  CHECK(study.parts[1].swept.empty());
  REQUIRE(study.runs.size() == 2 * 3 * 3 + 3 * 3);
  std::size_t i = 0;
  for (double epsilon : {0.1, 0.2})
    for (std::size_t t = 0; t < 3; ++t)
      for (std::size_t r = 0; r < 3; ++r, ++i) {
        const RunSpec& run = study.runs[i];
        CHECK(run.part == "concrete");
        CHECK(run.settings.algorithm == Algorithm::sarsa);
        CHECK(run.settings.parameters.sarsa.epsilon == epsilon);
        CHECK(run.swept == Assignments{{"epsilon", epsilon == 0.1 ? "0.1" : "0.2"}});
        CHECK(run.task == t);
        CHECK(run.run == r);
        CHECK(run.settings.episodes == 20);
        CHECK_FALSE(run.settings.max_steps.has_value());
        CHECK(run.stage == 0);
      }
  for (std::size_t t = 0; t < 3; ++t)
    for (std::size_t r = 0; r < 3; ++r, ++i) {
      CHECK(study.runs[i].part == "s2l");
      CHECK(study.runs[i].task == t);
      CHECK(study.runs[i].run == r);
      CHECK(study.runs[i].settings.max_steps == std::optional<std::size_t>(50));
      CHECK(study.runs[i].swept.empty());
    }
  CHECK(study.num_stages() == 1);
}

TEST_CASE("task grids: cartesian product in sorted key order, arrays of grids concatenated",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "grid"
runs = 1
[[domain]]
file = "a.rmdp"
tasks = { slip = ["p0", "p10"], goal = [1, 2, 3] }
[[domain]]
file = "b.rmdp"
tasks = [{ goal = 5 }, { goal = [6, 7], fast = true }]
[[domain]]
file = "b.rmdp"
[[algorithm]]
name = "a"
algorithm = "active"
)");
  std::vector<Assignments> tasks;
  for (const StudyTask& task : study.tasks) tasks.push_back(task.parameters);
  const std::vector<Assignments> expected = {{{"goal", "1"}, {"slip", "p0"}},
                                             {{"goal", "1"}, {"slip", "p10"}},
                                             {{"goal", "2"}, {"slip", "p0"}},
                                             {{"goal", "2"}, {"slip", "p10"}},
                                             {{"goal", "3"}, {"slip", "p0"}},
                                             {{"goal", "3"}, {"slip", "p10"}},
                                             {{"goal", "5"}},
                                             {{"fast", "true"}, {"goal", "6"}},
                                             {{"fast", "true"}, {"goal", "7"}},
                                             {}};
  CHECK(tasks == expected);
  CHECK(study.tasks[6].domain_file.filename() == "b.rmdp");
  CHECK(study.tasks[6].domain_sha256 == rmdp::test::sha256_hex("domain b; // second\n"));
  CHECK(study.tasks[0].domain_sha256 == rmdp::test::sha256_hex("domain a; // first\n"));
  CHECK(study.runs.size() == 10);
}

TEST_CASE("a part's grid is the product of its swept keys in sorted order",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "sweep"
runs = 1
[[domain]]
file = "a.rmdp"
[[algorithm]]
name = "p"
algorithm = "passive"
trace_decay = [0.5, 0.9]
epsilon = [0.1, 0.2, 0.3]
abstracted_types = [["cell"], []]
)");
  CHECK(study.parts[0].swept ==
        std::vector<std::string>{"abstracted_types", "epsilon", "trace_decay"});
  REQUIRE(study.runs.size() == 12);
  // abstracted_types varies slowest, trace_decay fastest.
  CHECK(study.runs[0].swept == Assignments{{"abstracted_types", "[\"cell\"]"},
                                           {"epsilon", "0.1"},
                                           {"trace_decay", "0.5"}});
  CHECK(study.runs[1].swept == Assignments{{"abstracted_types", "[\"cell\"]"},
                                           {"epsilon", "0.1"},
                                           {"trace_decay", "0.9"}});
  CHECK(study.runs[2].settings.parameters.sarsa.epsilon == 0.2);
  CHECK(study.runs[6].abstraction.abstracted_types == std::vector<std::string>{});
  CHECK(study.runs[0].abstraction.abstracted_types == std::vector<std::string>{"cell"});
}

TEST_CASE("defaults: the entry's, then [defaults], then [experiment], then the learners'",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "defaults"
runs = 1
episodes = 30
max_steps = 40
[[domain]]
file = "a.rmdp"
[defaults]
epsilon = 0.3
episodes = 50
semantics = "core"
save = ["q"]
[[algorithm]]
name = "own"
algorithm = "s2l"
epsilon = 0.05
episodes = 60
discount = 0.9
[[algorithm]]
name = "inherited"
algorithm = "passive"
)");
  REQUIRE(study.runs.size() == 2);
  const RunSpec& own = study.runs[0];
  const RunSpec& inherited = study.runs[1];
  CHECK(own.settings.parameters.sarsa.epsilon == 0.05);
  CHECK(own.settings.episodes == 60);
  CHECK_FALSE(own.discount_from_task);
  CHECK(own.settings.parameters.sarsa.discount == 0.9);
  CHECK(inherited.settings.parameters.sarsa.epsilon == 0.3);
  CHECK(inherited.settings.episodes == 50);
  CHECK(inherited.discount_from_task);
  CHECK(own.settings.max_steps == std::optional<std::size_t>(40));
  CHECK(inherited.abstraction.semantics == abstraction::Semantics::core);
  CHECK(inherited.save_q);
  CHECK_FALSE(inherited.save_abstract_policy);
  // The learners' own defaults where nothing is said.
  const agents::S2lParameters paper;
  CHECK(inherited.settings.parameters.sarsa.learning_rate == paper.sarsa.learning_rate);
  CHECK(inherited.settings.parameters.sarsa.trace_cutoff == paper.sarsa.trace_cutoff);
  CHECK(inherited.settings.parameters.initial_temperature == 0.0);
  CHECK(inherited.settings.parameters.temperature_step == paper.temperature_step);
  CHECK(inherited.settings.eval_every == 0);
  CHECK_FALSE(inherited.abstraction.abstracted_types.has_value());
}

TEST_CASE("seeds: derive_seed(base, seed_stream + task), run r seeded derive_seed(that, r)",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "seeds"
seed = "18446744073709551615"
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [1, 2] }
[[algorithm]]
name = "x"
algorithm = "sarsa"
[[algorithm]]
name = "y"
algorithm = "active"
[[algorithm]]
name = "z"
algorithm = "s2l"
seed_stream = 1000
)");
  CHECK(study.seed == 18446744073709551615ULL);
  REQUIRE(study.runs.size() == 12);
  for (const RunSpec& run : study.runs) {
    const std::uint64_t stream = run.part == "z" ? 1000 : 0;
    CHECK(run.settings.seed == derive_seed(study.seed, stream + run.task));
    CHECK(run.seed() == derive_seed(derive_seed(study.seed, stream + run.task), run.run));
    CHECK(run.settings.first_run == run.run);
    CHECK(run.settings.runs == 1);
  }
  // Common random numbers: parts with the same stream see the same seeds per task and run.
  CHECK(study.runs[0].seed() == study.runs[4].seed());
  CHECK(study.runs[0].seed() != study.runs[8].seed());
  CHECK(resolved_settings_json(study, study.runs[0])
            .find("\"seed\":\"" + std::to_string(study.runs[0].settings.seed) + "\"") !=
        std::string::npos);
}

TEST_CASE("ids stay when comments or the order of keys change, and change with any setting",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const std::vector<std::string> base = ids_of(f.read(two_parts));
  const std::string reordered = R"(
# the same study, written differently
[[algorithm]]
epsilon = [0.1, 0.2]   # swept
algorithm = "sarsa"
name = "concrete"

[[domain]]
tasks = { goal = [4, 12, 81] }
file = "./a.rmdp"

[experiment]
episodes = 20
runs = 3
seed = "7"
name = "demo"

[[algorithm]]
max_steps = 50
algorithm = "s2l"
name = "s2l"
)";
  CHECK(ids_of(f.read(reordered)) == base);

  const auto changed = [&](const std::string& from, const std::string& to) {
    std::string text = two_parts;
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return ids_of(f.read(text));
  };
  const auto count_changed = [&](const std::vector<std::string>& ids) {
    REQUIRE(ids.size() == base.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) n += ids[i] != base[i] ? 1 : 0;
    return n;
  };
  // Changing the s2l part's horizon changes its 9 runs only.
  CHECK(count_changed(changed("max_steps = 50", "max_steps = 51")) == 9);
  CHECK(count_changed(changed("max_steps = 50", "max_steps = 50\nepsilon = 0.25")) == 9);
  CHECK(count_changed(changed("max_steps = 50", "max_steps = 50\nsemantics = \"core\"")) == 9);
  CHECK(count_changed(changed("epsilon = [0.1, 0.2]", "epsilon = [0.1, 0.3]")) == 9);
  CHECK(count_changed(changed("episodes = 20", "episodes = 21")) == base.size());
  CHECK(count_changed(changed("seed = 7", "seed = 8")) == base.size());
  CHECK(count_changed(changed("goal = [4, 12, 81]", "goal = [4, 12, 80]")) == 2 * 3 + 3);
  // A changed domain file changes every run on it.
  f.folder.write("a.rmdp", "domain a; // edited\n");
  CHECK(count_changed(ids_of(f.read(two_parts))) == base.size());
}

TEST_CASE("leave-one-out transfer within a file: sources, stages and saved policies",
          "[experiment][experiment_file]") {
  StudyFixture f;
  const Study study = f.read(R"(
[experiment]
name = "transfer"
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [1, 2, 3] }
[[domain]]
file = "b.rmdp"
tasks = { goal = [8, 9] }
[[algorithm]]
name = "reuse"
algorithm = "s2l"
seed_stream = 1000
epsilon = [0.1, 0.2]
transfer = { from = "s2l", tasks = "others" }
[[algorithm]]
name = "s2l"
algorithm = "s2l"
[[algorithm]]
name = "all"
algorithm = "s2l"
initial_temperature = 3.0
transfer = { from = "s2l", tasks = "all" }
)");
  CHECK(study.num_stages() == 2);
  REQUIRE(study.runs.size() == 5 * 2 + 2 * 5 * 2 + 5 * 2);
  // Stage 0 (the source part) first, then the targets in declaration order.
  for (std::size_t i = 0; i < 10; ++i) {
    CHECK(study.runs[i].part == "s2l");
    CHECK(study.runs[i].stage == 0);
    CHECK(study.runs[i].save_abstract_policy);
    CHECK(study.runs[i].sources.empty());
  }
  std::map<std::pair<std::size_t, std::size_t>, std::string> source_id;
  for (std::size_t i = 0; i < 10; ++i)
    source_id[{study.runs[i].task, study.runs[i].run}] = study.runs[i].id;
  for (std::size_t i = 10; i < study.runs.size(); ++i) {
    const RunSpec& run = study.runs[i];
    CHECK(run.stage == 1);
    CHECK(run.part == (i < 30 ? "reuse" : "all"));
    REQUIRE(run.transfer.has_value());
    CHECK(run.transfer->part == "s2l");
    CHECK(run.transfer->experiment.empty());
    CHECK(run.transfer->include_own_task == (run.part == "all"));
    CHECK(run.settings.parameters.initial_temperature == (run.part == "all" ? 3.0 : 10.0));
    CHECK_FALSE(run.save_abstract_policy);
    std::vector<std::size_t> expected;
    const std::vector<std::size_t> same_file =
        run.task < 3 ? std::vector<std::size_t>{0, 1, 2} : std::vector<std::size_t>{3, 4};
    for (std::size_t t : same_file)
      if (t != run.task || run.part == "all") expected.push_back(t);
    std::vector<std::size_t> tasks;
    for (const SourceRun& source : run.sources) {
      tasks.push_back(source.task);
      CHECK(source.run == run.run);
      CHECK(source.results.empty());
      CHECK(source.id == source_id.at({source.task, source.run}));
    }
    CHECK(tasks == expected);
  }
  // The sources' ids are part of the target's identity.
  CHECK(resolved_settings_json(study, study.runs[10]).find(study.runs[10].sources[0].id) !=
        std::string::npos);
}

TEST_CASE("transfer from another experiment file: its runs are the sources, with their folder",
          "[experiment][experiment_file]") {
  StudyFixture f;
  f.folder.write("sources/source.toml", R"(
[experiment]
name = "sources"
runs = 3
[[domain]]
file = "../a.rmdp"
tasks = { goal = [1, 2, 3] }
[[algorithm]]
name = "learned"
algorithm = "s2l"
save = ["abstract_policy"]
)");
  const Study source = read_experiment_file(f.folder.path() / "sources/source.toml");
  const Study study = f.read(R"(
[experiment]
name = "target"
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [2, 4] }
[[algorithm]]
name = "reuse"
algorithm = "s2l"
transfer = { from = "learned", experiment = "sources/source.toml", results = "out/sources" }
)");
  REQUIRE(study.runs.size() == 4);
  CHECK(study.num_stages() == 2);
  const RunSpec& run = study.runs[0];  // goal 2: leave-one-out drops the source's goal 2
  CHECK(run.stage == 1);
  REQUIRE(run.transfer.has_value());
  CHECK(run.transfer->experiment == (f.folder.path() / "sources/source.toml").lexically_normal());
  CHECK(run.transfer->results == (f.folder.path() / "out/sources").lexically_normal());
  CHECK(run.transfer->experiment_as_written == "sources/source.toml");
  CHECK(run.transfer->results_as_written == "out/sources");
  REQUIRE(run.sources.size() == 2);
  CHECK(run.sources[0].task == 0);
  CHECK(run.sources[1].task == 2);
  for (const SourceRun& s : run.sources) {
    CHECK(s.results == (f.folder.path() / "out/sources").lexically_normal());
    CHECK(s.results_as_written == "out/sources");
    const auto same = std::find_if(source.runs.begin(), source.runs.end(), [&](const RunSpec& r) {
      return r.task == s.task && r.run == s.run;
    });
    REQUIRE(same != source.runs.end());
    CHECK(s.id == same->id);
  }
  CHECK(study.runs[2].sources.size() == 3);  // goal 4 is not among the source's tasks

  // Files are read in turn: a study reusing one that itself reuses another is a stage further.
  f.folder.write("middle.toml", R"(
[experiment]
name = "middle"
runs = 2
[[domain]]
file = "a.rmdp"
tasks = { goal = [1, 2] }
[[algorithm]]
name = "again"
algorithm = "s2l"
save = ["abstract_policy"]
transfer = { from = "learned", experiment = "sources/source.toml", results = "out/sources" }
)");
  const Study last = f.read(R"(
[experiment]
name = "last"
runs = 1
[[domain]]
file = "a.rmdp"
tasks = { goal = 3 }
[[algorithm]]
name = "third"
algorithm = "s2l"
transfer = { from = "again", experiment = "middle.toml", results = "out/middle" }
)");
  const Study middle = read_experiment_file(f.folder.path() / "middle.toml");
  REQUIRE(last.runs.size() == 1);
  CHECK(last.runs[0].stage == 2);
  REQUIRE(last.runs[0].sources.size() == 2);
  CHECK(last.runs[0].sources[0].id == middle.runs[0].id);  // again, goal 1, run 0
  CHECK(last.runs[0].sources[1].id == middle.runs[2].id);  // again, goal 2, run 0
}

TEST_CASE("overrides set keys by dotted path before the file is checked",
          "[experiment][experiment_file][overrides]") {
  StudyFixture f;
  const Study plain = f.read(two_parts);
  const Study changed = f.read(two_parts, {{"experiment.runs", "2"},
                                           {"algorithm.s2l.epsilon", "[0.1, 0.3]"},
                                           {"algorithm.concrete.semantics", "\"core\""},
                                           {"domain.0.tasks", "{ goal = [4, 12] }"},
                                           {"experiment.runs", "1"}});  // the later one wins
  CHECK(changed.runs.size() == 2 * 2 * 1 + 2 * 2 * 1);
  CHECK(changed.parts[1].swept == std::vector<std::string>{"epsilon"});
  CHECK(changed.runs[0].abstraction.semantics == abstraction::Semantics::core);
  CHECK(first_difference(plain.resolved_json, changed.resolved_json).has_value());
  const Study defaults = f.read(two_parts, {{"defaults.trace_decay", "0.5"}});
  for (const RunSpec& run : defaults.runs) CHECK(run.settings.parameters.sarsa.trace_decay == 0.5);
  CHECK(*first_difference(plain.resolved_json, defaults.resolved_json) ==
        "defaults.trace_decay: added");
}

TEST_CASE("a bad override is reported as the override, not as a place in the file",
          "[experiment][experiment_file][overrides]") {
  StudyFixture f;
  CHECK(expect_error(f, two_parts, {{"experiment.runs", "0"}}) ==
        (f.folder.path() / "study.toml").string() +
            ": override 1 (experiment.runs): must be at least 1, got 0");
  CHECK(expect_error(f, two_parts,
                     {{"experiment.runs", "2"}, {"algorithm.s2l.epsilon", "[0.1, 2]"}}) ==
        (f.folder.path() / "study.toml").string() +
            ": override 2 (algorithm.s2l.epsilon): must be in [0, 1], got 2");
  const std::string prefix = (f.folder.path() / "study.toml").string() + ": override 1 (";
  CHECK(expect_error(f, two_parts, {{"experiment.rnus", "2"}}) ==
        prefix + "experiment.rnus): unknown key; did you mean runs?");
  CHECK(expect_error(f, two_parts, {{"algorithm.nope.epsilon", "0.1"}}) ==
        prefix + "algorithm.nope.epsilon): no entry of algorithm is named or numbered nope");
  CHECK(
      expect_error(f, two_parts, {{"algorithm.s2l.semantics", "core"}})
          .starts_with(prefix + "algorithm.s2l.semantics): the value core is not a TOML value ("));
  CHECK(expect_error(f, two_parts, {{"domain.0.file", "\"missing.rmdp\""}}) ==
        prefix +
            "domain.0.file): no such domain file: " + (f.folder.path() / "missing.rmdp").string());
  // A key inside an overriding table is named after the override.
  CHECK(expect_error(f, two_parts, {{"algorithm.s2l.transfer", "{ from = \"concrete\" }"}}) ==
        prefix + "algorithm.s2l.transfer): algorithm[1].transfer.from: the source part concrete " +
            "is sarsa, which learns no abstract policy");
  CHECK(
      expect_error(f, "[experiment]\nname = \"x\"\nruns = 1\n", {{"algorithm.a.epsilon", "0.1"}}) ==
      prefix + "algorithm.a.epsilon): the file has no [[algorithm]] entries");
  CHECK(expect_error(f, two_parts, {{"experiment.name.x", "1"}}) ==
        prefix + "experiment.name.x): experiment.name is a string, not a table");
  const auto e = rmdp::test::expect_throw<ExperimentFileError>([&] {
    f.read(two_parts, {{"experiment.episodes", "2"}, {"experiment.runs", "-1"}});
  });
  CHECK(e.override_number() == 2);
  CHECK(e.key() == "experiment.runs");
  CHECK(e.line() == 0);
}

TEST_CASE("first_difference names the first key that differs", "[experiment][experiment_file]") {
  CHECK_FALSE(first_difference(R"({"a":1,"b":[1,2]})", R"({"a":1,"b":[1,2]})").has_value());
  CHECK(*first_difference(R"({"a":1,"b":{"c":"x"}})", R"({"a":1,"b":{"c":"y"}})") ==
        R"(b.c: was "x", now "y")");
  CHECK(*first_difference(R"({"a":1})", R"({"a":1,"b":2})") == "b: added");
  CHECK(*first_difference(R"({"a":1,"b":2})", R"({"b":2})") == "a: removed");
  CHECK(*first_difference(R"({"l":[{"x":1},{"x":2}]})", R"({"l":[{"x":1},{"x":3}]})") ==
        "l[1].x: was 2, now 3");
  CHECK(*first_difference(R"({"l":[1]})", R"({"l":[1,2]})") == "l[1]: added");
  StudyFixture f;
  const Study a = f.read(two_parts);
  CHECK_FALSE(first_difference(a.resolved_json, f.read(two_parts).resolved_json).has_value());
  std::string text = two_parts;
  text.replace(text.find("runs = 3"), 8, "runs = 4");
  CHECK(*first_difference(a.resolved_json, f.read(text).resolved_json) ==
        "experiment.runs: was 3, now 4");
  // A key of [experiment] or [defaults] is named as written, not as the entries it sets.
  text = two_parts;
  text.replace(text.find("episodes = 20"), 13, "episodes = 21");
  const Study more = f.read(text);
  REQUIRE(more.runs[0].settings.episodes == 21);
  CHECK(*first_difference(a.resolved_json, more.resolved_json) ==
        "experiment.episodes: was 20, now 21");
  const std::string with_defaults = two_parts + "[defaults]\ntrace_decay = 0.5\n";
  text = with_defaults;
  text.replace(text.find("trace_decay = 0.5"), 17, "trace_decay = 0.7");
  CHECK(*first_difference(f.read(with_defaults).resolved_json, f.read(text).resolved_json) ==
        "defaults.trace_decay: was 0.5, now 0.7");
  // An entry's own key is still named by its entry.
  text = two_parts;
  text.replace(text.find("max_steps = 50"), 14, "max_steps = 60");
  CHECK(*first_difference(a.resolved_json, f.read(text).resolved_json) ==
        "algorithm[1].max_steps: was 50, now 60");
  // An edited domain file is a changed study too.
  const std::string old_sha = a.tasks[0].domain_sha256;
  f.folder.write("a.rmdp", "domain a; // edited\n");
  const Study edited = f.read(two_parts);
  CHECK(*first_difference(a.resolved_json, edited.resolved_json) ==
        "domain[0].sha256: was \"" + old_sha + "\", now \"" + edited.tasks[0].domain_sha256 + "\"");
}

TEST_CASE("every diagnostic of diagnostics/<case>.toml is diagnostics/<case>.expect",
          "[experiment][experiment_file][diagnostics]") {
  // what() of the error: FILE:LINE:COLUMN: KEY: problem; a good file prints its run count.
  rmdp::test::check_golden_files(
      fs::path(RMDP_SOURCE_DIR) / "tests/5_applications/experiment/diagnostics",
      [](const fs::path& input) {
        try {
          const Study study = read_experiment_file(input);
          return "no error: " + std::to_string(study.runs.size()) + " runs\n";
        } catch (const ExperimentFileError& e) {
          return std::string(e.what()) + "\n";
        }
      },
      ".toml");
}
