#include "rmdp/5_applications/experiment/slurm_job.hpp"

#include <cerrno>
#include <cstring>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <system_error>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/program.hpp"

namespace rmdp::experiment {

namespace {

namespace fs = std::filesystem;

// A word for bash: single quotes keep everything literal; a quote inside is closed, escaped and
// reopened.
std::string shell_quoted(const std::string& word) {
  std::string quoted = "'";
  for (const char c : word) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  return quoted + "'";
}

// A word of an `#SBATCH` line. sbatch splits these lines itself, not through a shell: whitespace
// separates words and an unquoted '#' starts a comment, but inside double quotes both are literal
// and a backslash makes the next character literal (so `\"` and `\\` stand for `"` and `\`).
std::string sbatch_quoted(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_./%=:,+-@") == std::string::npos;
  if (plain) return word;
  std::string quoted = "\"";
  for (const char c : word) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

// sbatch expands %A, %a, %j, ... in --output; a literal '%' of the path is written "%%".
std::string output_pattern(const std::string& path) {
  std::string pattern;
  for (const char c : path) {
    pattern += c;
    if (c == '%') pattern += '%';
  }
  return pattern;
}

void check_path(const fs::path& path, const char* setting) {
  const std::string name = std::string("SlurmJobSettings::") + setting;
  if (path.empty()) throw SettingsError(name, "must not be empty");
  if (!path.is_absolute())
    throw SettingsError(name, "must be an absolute path, got \"" + path.string() + "\"");
  // Neither a job script nor an #SBATCH line can hold a line break inside a word.
  if (path.string().find_first_of("\n\r") != std::string::npos)
    throw SettingsError(name, "must not contain a line break, got \"" + path.string() + "\"");
}

void check_settings(const SlurmJobSettings& s) {
  check_path(s.rmdp, "rmdp");
  check_path(s.experiment_file, "experiment_file");
  check_path(s.out, "out");
  // A backslash in an --output pattern turns off its %A/%a: every array task would write one log.
  if (s.out.string().find('\\') != std::string::npos)
    throw SettingsError("SlurmJobSettings::out",
                        "must not contain a backslash, got \"" + s.out.string() + "\"");
  const auto at_least_one = [](std::size_t value, const char* setting) {
    if (value < 1)
      throw SettingsError(std::string("SlurmJobSettings::") + setting,
                          "must be at least 1, got " + std::to_string(value));
  };
  at_least_one(s.shards, "shards");
  at_least_one(s.stages, "stages");
  at_least_one(s.jobs, "jobs");
  for (const std::string& option : s.sbatch_options) {
    // An option is one #SBATCH line: a line break would smuggle another line (or shell code
    // after the directives) into the script.
    if (option.empty() || option[0] != '-' || option.find_first_of("\n\r") != std::string::npos)
      throw SettingsError(
          "SlurmJobSettings::sbatch_options",
          "must each be one sbatch option starting with '-', got \"" + option + "\"");
  }
}

void write_script(std::ostream& out, const SlurmJobSettings& s, std::size_t stage) {
  const std::string shards = std::to_string(s.shards);
  const std::string stage_name = "stage" + std::to_string(stage);
  std::string log_pattern = output_pattern((s.out / "slurm").string());
  log_pattern += "/" + stage_name + "-%A_%a.out";
  out << "#!/bin/bash\n"
      << "# Stage " << stage << " of " << s.stages << " of the study in " << s.out.string() << ":\n"
      << "# array task k of 1.." << shards << " runs shard k/" << shards
      << " of the stage's runs. Written by rmdp; submit the stages\n"
      << "# in order, each after the previous one succeeded (sbatch --dependency=afterok:JOB).\n"
      << "#SBATCH --job-name="
      << sbatch_quoted("rmdp-" + s.experiment_file.stem().string() + "-" + stage_name) << "\n"
      << "#SBATCH --array=1-" << shards << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=" << s.jobs << "\n"
      << "#SBATCH --output=" << sbatch_quoted(log_pattern) << "\n"
      << "#SBATCH --kill-on-invalid-dep=yes\n";
  for (const std::string& option : s.sbatch_options)
    out << "#SBATCH " << sbatch_quoted(option) << "\n";
  out << "set -eu\n"
      << "exec " << shell_quoted(s.rmdp.string()) << " run "
      << shell_quoted(s.experiment_file.string()) << " --output " << shell_quoted(s.out.string())
      << " --shard \"${SLURM_ARRAY_TASK_ID}/" << shards << "\" --stage " << stage << " --jobs "
      << s.jobs;
  for (const std::string& argument : s.run_arguments) out << " " << shell_quoted(argument);
  out << "\n";
}

}  // namespace

std::vector<fs::path> write_slurm_scripts(const SlurmJobSettings& settings) {
  check_settings(settings);
  const fs::path folder = settings.out / "slurm";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw Error("cannot create \"" + folder.string() + "\": " + ec.message());
  std::vector<fs::path> scripts;
  for (std::size_t stage = 0; stage < settings.stages; ++stage) {
    const fs::path script = folder / ("stage" + std::to_string(stage) + ".sbatch");
    write_file_atomically(script, [&](std::ostream& out) { write_script(out, settings, stage); });
    scripts.push_back(script);
  }
  return scripts;
}

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

// What the user must know when a later stage fails to submit: the earlier ones are queued.
std::string submitted_so_far(const std::vector<fs::path>& scripts,
                             const std::vector<std::string>& ids) {
  if (ids.empty()) return "";
  std::string text = " (already submitted:";
  for (std::size_t i = 0; i < ids.size(); ++i)
    text += (i ? ", job " : " job ") + ids[i] + " for " + scripts[i].filename().string();
  return text + ")";
}

// --parsable prints "ID" or "ID;CLUSTER".
std::string job_id_of(const std::string& out) {
  std::string line = trimmed(out);
  const auto newline = line.find_last_of('\n');
  if (newline != std::string::npos) line = line.substr(newline + 1);
  const std::string id = trimmed(line.substr(0, line.find(';')));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) return "";
  return id;
}

}  // namespace

std::vector<std::string> submit_slurm_scripts(const std::vector<fs::path>& scripts,
                                              const std::string& sbatch) {
  if (sbatch.empty()) throw std::invalid_argument("submit_slurm_scripts: no sbatch program named");
  std::vector<std::string> ids;
  for (const fs::path& script : scripts) {
    std::vector<std::string> args{sbatch, "--parsable"};
    if (!ids.empty()) args.push_back("--dependency=afterok:" + ids.back());
    args.push_back(script.string());
    const std::optional<ProgramOutput> result = run_program(args);
    if (!result)
      throw Error(sbatch +
                  (sbatch.find('/') == std::string::npos ? " not found on PATH" : " not found") +
                  submitted_so_far(scripts, ids));
    const std::string message =
        trimmed(result->messages.empty() ? result->output : result->messages);
    if (result->status != 0)
      throw Error(sbatch + " refused \"" + script.string() + "\" (exit status " +
                  std::to_string(result->status) + ")" +
                  (message.empty() ? std::string() : ": " + message) +
                  submitted_so_far(scripts, ids));
    const std::string id = job_id_of(result->output);
    if (id.empty())
      throw Error(sbatch + " printed no job id for \"" + script.string() + "\": \"" +
                  trimmed(result->output) + "\"" + submitted_so_far(scripts, ids));
    ids.push_back(id);
  }
  return ids;
}

}  // namespace rmdp::experiment
