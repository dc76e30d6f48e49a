#include <catch2/catch.hpp>

#include "setting_flags.hpp"

using namespace rmdp::cli;

TEST_CASE("a setting given by a flag is reported under the flag's name", "[cli]") {
  CHECK(flag_of_setting("CompileOptions::max_states") == "--max-states");
  CHECK(settings_message("CompileOptions::max_states", "must be at least 1, got 0") ==
        "--max-states: must be at least 1, got 0");
}

TEST_CASE("a setting no flag sets keeps the library's name", "[cli]") {
  CHECK_FALSE(flag_of_setting("NoSuchSettings::field").has_value());
  CHECK(settings_message("NoSuchSettings::field", "must be positive") ==
        "NoSuchSettings::field must be positive");
}

TEST_CASE("the abstraction settings are reported under the abstraction flags", "[cli]") {
  CHECK(flag_of_setting("AbstractionSettings::abstracted_types") == "--abstract-types");
  CHECK(flag_of_setting("AbstractionSettings::left_out_predicates") == "--leave-out");
  CHECK(flag_of_setting("AbstractionSettings::explore_by") == "--explore-by");
  CHECK(flag_of_setting("AbstractionSettings::explore_all") == "--explore-all");
  CHECK(flag_of_setting("AbstractionSettings::explore_except") == "--explore-except");
  // Another setting the problem names is written as its flag too.
  CHECK(settings_message("AbstractionSettings::explore_by",
                         "has no effect when every abstract action is explored "
                         "(AbstractionSettings::explore_all)") ==
        "--explore-by: has no effect when every abstract action is explored (--explore-all)");
}

TEST_CASE("the learners' settings are reported under the flags of rmdp learn", "[cli]") {
  CHECK(flag_of_setting("ExperimentSettings::episodes") == "--episodes");
  CHECK(flag_of_setting("ExperimentSettings::algorithm") == "--algo");
  CHECK(flag_of_setting("SarsaLambdaParameters::trace_decay") == "--lambda");
  CHECK(flag_of_setting("S2lParameters::initial_temperature") == "--tau0");
  CHECK(settings_message("ExperimentSettings::runs", "must be at least 1, got 0") ==
        "--runs: must be at least 1, got 0");
  // No flag sets the results' memory budget: the library's name stays.
  CHECK_FALSE(flag_of_setting("ExperimentSettings::memory_budget").has_value());
}

TEST_CASE("settings named inside a library message are written as their flags", "[cli]") {
  CHECK(
      with_flag_names("more than 10 reachable states (CompileOptions::max_states); about 1 MiB") ==
      "more than 10 reachable states (--max-states); about 1 MiB");
  CHECK(with_flag_names("the budget of 4.0 GiB (CompileOptions::memory_budget): after 3 states") ==
        "the budget of 4.0 GiB (--memory-limit): after 3 states");
  CHECK(with_flag_names("linked abstract actions (AbstractionSettings::action_variables = linked); "
                        "policy files") ==
        "linked abstract actions (--action-variables linked); policy files");
  // Every occurrence; settings without a flag and bare names stay as they are.
  CHECK(with_flag_names("(CompileOptions::max_states) and (CompileOptions::max_states)") ==
        "(--max-states) and (--max-states)");
  CHECK(with_flag_names("(ExperimentSettings::memory_budget) CompileOptions::max_states") ==
        "(ExperimentSettings::memory_budget) CompileOptions::max_states");
}

TEST_CASE("the study runner's settings are reported under the flags of rmdp run", "[cli]") {
  CHECK(flag_of_setting("StudyRunSettings::shard") == "--shard");
  CHECK(flag_of_setting("StudyRunSettings::jobs") == "--jobs");
  CHECK(flag_of_setting("StudyRunSettings::stage") == "--stage");
  CHECK(with_flag_names("start a new study there (StudyRunSettings::new_study)") ==
        "start a new study there (--new-study)");
  CHECK(flag_of_setting("ExperimentSettings::first_run") == "--first-run");
}
