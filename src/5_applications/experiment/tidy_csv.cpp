#include "rmdp/5_applications/experiment/tidy_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "rmdp/5_applications/experiment/output.hpp"
#include "rmdp/5_applications/experiment/report_groups.hpp"

namespace rmdp::experiment {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_number(double value) {
  if (std::isnan(value)) return {};
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (error != std::errc()) throw std::logic_error("csv_number: formatting failed");
  return std::string(buffer, end);
}

namespace {

void add_name(std::vector<std::string>& names, const std::string& name) {
  if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
}

// The value of `name` among `assignments`, or an empty field.
std::string value_of(const Assignments& assignments, const std::string& name) {
  for (const auto& [key, value] : assignments)
    if (key == name) return csv_field(value);
  return {};
}

}  // namespace

std::vector<std::string> task_parameter_names(const StoredStudy& study) {
  std::vector<std::string> names;
  for (const StudyTask& task : study.tasks)
    for (const auto& [key, value] : task.parameters) add_name(names, key);
  return names;
}

std::vector<std::string> swept_parameter_names(const StoredStudy& study) {
  std::vector<std::string> names;
  for (const StudyPart& part : study.parts)
    for (const std::string& key : part.swept) add_name(names, key);
  return names;
}

void write_runs_csv(std::ostream& out, const StoredStudy& study) {
  const std::vector<std::string> task_names = task_parameter_names(study);
  const std::vector<std::string> swept_names = swept_parameter_names(study);
  const std::vector<std::string> domains = task_domains(study);
  out << "domain";
  for (const std::string& name : task_names) out << ',' << csv_field("task." + name);
  out << ",part,algorithm";
  for (const std::string& name : swept_names) out << ',' << csv_field("param." + name);
  out << ',' << episodes_csv_header << '\n';
  for (const StoredRun& run : study.runs) {
    std::string prefix = csv_field(domains[run.task]);
    for (const std::string& name : task_names)
      prefix += "," + value_of(study.tasks[run.task].parameters, name);
    prefix += "," + csv_field(run.part) + "," + to_string(run.algorithm);
    for (const std::string& name : swept_names) prefix += "," + value_of(run.swept, name);
    // The episode columns exactly as the run's own episodes.csv has them.
    ExperimentResult one;
    one.runs.resize(1);
    one.runs[0].run = run.run;
    one.runs[0].seed = run.seed;
    one.runs[0].episodes = run.episodes;
    std::ostringstream episodes;
    write_episodes_csv(episodes, one);
    const std::string text = episodes.str();
    std::size_t from = text.find('\n') + 1;  // past the header
    for (std::size_t end; (end = text.find('\n', from)) != std::string::npos; from = end + 1)
      out << prefix << ',' << std::string_view(text).substr(from, end - from) << '\n';
  }
}

}  // namespace rmdp::experiment
