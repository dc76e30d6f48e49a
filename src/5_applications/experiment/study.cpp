#include "rmdp/5_applications/experiment/study.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "part_keys.hpp"

namespace rmdp::experiment {

std::size_t Study::num_stages() const {
  std::size_t stages = 0;
  for (const RunSpec& run : runs) stages = std::max(stages, run.stage + 1);
  return stages;
}

std::string resolved_settings_json(const Study& study, const RunSpec& run) {
  const StudyTask& task = study.tasks.at(run.task);
  const learn::SarsaLambdaParameters& s = run.settings.parameters.sarsa;
  const abstraction::AbstractionSettings& a = run.abstraction;
  nlohmann::json j;
  j["domain_sha256"] = task.domain_sha256;
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [name, value] : task.parameters) parameters[name] = value;
  j["task_parameters"] = parameters;
  j["part"] = run.part;
  j["algorithm"] = to_string(run.settings.algorithm);
  j["epsilon"] = s.epsilon;
  j["learning_rate"] = s.learning_rate;
  // The task's discount is fixed by the domain file and its parameters, both hashed above.
  j["discount"] = run.discount_from_task ? nlohmann::json(nullptr) : nlohmann::json(s.discount);
  j["trace_decay"] = s.trace_decay;
  j["trace_cutoff"] = s.trace_cutoff;
  j["initial_q"] = s.initial_q;
  j["initial_temperature"] = run.settings.parameters.initial_temperature_for(run.sources.size());
  j["temperature_step"] = run.settings.parameters.temperature_step;
  j["episodes"] = run.settings.episodes;
  j["max_steps"] =
      run.settings.max_steps ? nlohmann::json(*run.settings.max_steps) : nlohmann::json(nullptr);
  j["eval_every"] = run.settings.eval_every;
  j["abstraction"] = {{"abstracted_types", a.abstracted_types ? nlohmann::json(*a.abstracted_types)
                                                              : nlohmann::json(nullptr)},
                      {"left_out_predicates", a.left_out_predicates},
                      {"explore_by", a.explore_by},
                      {"action_variables", abstraction::to_string(a.action_variables)},
                      {"semantics", abstraction::to_string(a.semantics)},
                      {"substitution", abstraction::to_string(a.substitution)}};
  // Settings added after studies were first stored enter only when they differ from their
  // defaults, so that the runs of existing study folders keep their ids and resume.
  if (a.explore_all) j["abstraction"]["explore_all"] = true;
  if (!a.explore_except.empty())
    j["abstraction"]["explore_except"] = detail::exclusions_json(a.explore_except);
  // Seeds as digit strings: JSON readers that hold numbers as doubles would round them.
  j["seed"] = std::to_string(run.settings.seed);
  j["run"] = run.run;
  nlohmann::json sources = nlohmann::json::array();
  for (const SourceRun& source : run.sources) sources.push_back(source.id);
  j["sources"] = sources;
  return j.dump();
}

}  // namespace rmdp::experiment
