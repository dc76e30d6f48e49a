#pragma once
// A small study built by hand (not read from an experiment file) over keys_doors, for the
// runner's tests.
//
// Parts: "sarsa" (evaluated every 4 episodes, saves q), "s2l" (saves its abstract policy) and
// "reuse" (S2L-RL reusing "s2l"'s runs on the other task: stage 1). Tasks goal=c14 and goal=c34.

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "rmdp/0_base/base/random.hpp"
#include "rmdp/5_applications/experiment/study.hpp"
#include "support/folder_files.hpp"

namespace rmdp::test {

inline experiment::Study hand_study(std::size_t runs = 2, std::size_t episodes = 12) {
  using experiment::Algorithm;
  experiment::Study study;
  study.name = "hand";
  study.file = "hand.toml";
  study.seed = 7;
  const std::filesystem::path domain =
      std::filesystem::path(RMDP_SOURCE_DIR) / "domains" / "keys_doors.rmdp";
  for (std::size_t t = 0; t < 2; ++t)
    study.tasks.push_back(
        {t, domain, "0123abcd", {{"goal", t == 0 ? "c14" : "c34"}}, domain.string()});
  study.parts.push_back({"sarsa", Algorithm::sarsa, {}, std::nullopt});
  study.parts.push_back({"s2l", Algorithm::s2l, {}, std::nullopt});
  const experiment::TransferSource transfer{"s2l", {}, {}, false, {}, {}, {}};
  study.parts.push_back({"reuse", Algorithm::s2l, {}, transfer});
  std::map<std::string, std::string> ids;  // "part/task/run" -> id
  std::size_t serial = 0;
  for (std::size_t p = 0; p < study.parts.size(); ++p) {
    for (std::size_t t = 0; t < 2; ++t) {
      for (std::size_t r = 0; r < runs; ++r) {
        experiment::RunSpec run;
        char id[17];
        std::snprintf(id, sizeof id, "%016zx", 0xabc000 + serial++);
        run.id = id;
        run.part = study.parts[p].name;
        run.task = t;
        run.run = r;
        run.settings.algorithm = study.parts[p].algorithm;
        run.settings.episodes = episodes;
        run.settings.max_steps = 60;
        run.settings.seed = derive_seed(study.seed, (p == 2 ? 1000 : 0) + t);
        run.settings.eval_every = p == 0 ? 4 : 0;
        run.save_q = p == 0;
        run.save_abstract_policy = p == 1;
        if (p == 2) {
          run.settings.parameters.initial_temperature = 10.0;
          run.transfer = transfer;
          run.sources.push_back(
              {ids["s2l/" + std::to_string(1 - t) + "/" + std::to_string(r)], 1 - t, r, {}, {}});
          run.stage = 1;
        }
        ids[run.part + "/" + std::to_string(t) + "/" + std::to_string(r)] = run.id;
        study.runs.push_back(run);
      }
    }
  }
  study.resolved_json = "{\"episodes\":" + std::to_string(episodes) +
                        ",\"name\":\"hand\",\"runs\":" + std::to_string(runs) + "}";
  return study;
}

}  // namespace rmdp::test
