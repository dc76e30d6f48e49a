#include "rmdp/5_applications/experiment/run_store.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "record_formats.hpp"
#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"
#include "rmdp/5_applications/experiment/experiment_file.hpp"

namespace rmdp::experiment {
namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* temporary_marker = ".tmp-";

std::string errno_text(int error) {
  return std::strerror(error);
}

std::string quoted(const fs::path& path) {
  return "\"" + path.string() + "\"";
}

Json assignments_json(const Assignments& assignments) {
  Json j = Json::object();
  for (const auto& [key, value] : assignments) j[key] = value;
  return j;
}

Json transfer_json(const std::optional<TransferSource>& transfer) {
  if (!transfer) return nullptr;
  Json j;
  j["from"] = transfer->part;
  j["tasks"] = transfer->include_own_task ? "all" : "others";
  j["experiment"] =
      transfer->experiment.empty() ? Json(nullptr) : Json(transfer->experiment_as_written);
  j["results"] = transfer->results.empty() ? Json(nullptr) : Json(transfer->results_as_written);
  if (!transfer->vary.empty()) j["vary"] = transfer->vary;
  return j;
}

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof buffer - 1) != 0 || buffer[0] == '\0') return "host";
  std::string name(buffer);
  // The name becomes part of a folder name: keep it to characters that are safe there.
  for (char& c : name)
    if (c == '/' || c == '\0') c = '_';
  return name;
}

void sync_path(const fs::path& path, bool folder) {
  const int fd = ::open(path.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) throw Error("cannot open " + quoted(path) + " to flush it: " + errno_text(errno));
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  // EINVAL: the file system does not sync this kind of file (it is then as durable as it gets).
  if (synced != 0 && error != EINVAL)
    throw Error("cannot flush " + quoted(path) + " to disk: " + errno_text(error));
}

/// Whether the folder or file at `path` was last changed more than `age` ago.
bool older_than(const fs::path& path, std::chrono::seconds age) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return false;
  return std::chrono::system_clock::now() - std::chrono::system_clock::from_time_t(st.st_mtime) >
         age;
}

/// A temporary run folder's name split into host and pid, or false when it is not one.
bool parse_temporary(const std::string& name, std::string& host, long& pid) {
  if (!name.starts_with(temporary_marker)) return false;
  const auto last_dash = name.rfind('-');
  if (last_dash == std::string::npos || last_dash == 0) return false;
  const auto pid_dash = name.rfind('-', last_dash - 1);
  if (pid_dash == std::string::npos || pid_dash == 0) return false;
  const auto host_dash = name.find('-', std::strlen(temporary_marker));
  if (host_dash == std::string::npos || host_dash >= pid_dash) return false;
  host = name.substr(host_dash + 1, pid_dash - host_dash - 1);
  const char* first = name.data() + pid_dash + 1;
  const char* end = name.data() + last_dash;
  const auto [ptr, error] = std::from_chars(first, end, pid);
  return error == std::errc() && ptr == end && pid > 0;
}

Json read_manifest(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read " + quoted(file) + ": " + errno_text(errno));
  std::stringstream text;
  text << in.rdbuf();
  Json j = Json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !record_format_problem(j, study_format).empty() || !j.contains("name") ||
      !j["name"].is_string() || !j.contains("resolved"))
    throw Error("the output folder " + quoted(file.parent_path()) + " holds a study.json " +
                "that is not a study's manifest (format " + study_format.name + ")");
  return j;
}

}  // namespace

std::string study_manifest_json(const Study& study) {
  Json j;
  j["format"] = study_format.name;
  j["format_version"] = study_format.version;
  j["name"] = study.name;
  // The name only, and the domain files as the experiment file writes them: the manifest must
  // not depend on the folder `rmdp run` was started in (provenance.json records that).
  j["experiment_file"] = study.file.filename().string();
  j["resolved"] = nlohmann::json::parse(study.resolved_json);
  j["seed"] = std::to_string(study.seed);
  Json tasks = Json::array();
  for (const StudyTask& task : study.tasks)
    tasks.push_back({{"index", task.index},
                     {"domain_file", task.domain_file_as_written},
                     {"domain_sha256", task.domain_sha256},
                     {"parameters", assignments_json(task.parameters)}});
  j["tasks"] = tasks;
  Json parts = Json::array();
  for (const StudyPart& part : study.parts)
    parts.push_back({{"name", part.name},
                     {"algorithm", to_string(part.algorithm)},
                     {"swept", part.swept},
                     {"transfer", transfer_json(part.transfer)}});
  j["parts"] = parts;
  Json runs = Json::array();
  for (const RunSpec& run : study.runs)
    runs.push_back({{"id", run.id},
                    {"part", run.part},
                    {"task", run.task},
                    {"run", run.run},
                    {"stage", run.stage},
                    {"swept", assignments_json(run.swept)}});
  j["runs"] = runs;
  return j.dump(2) + "\n";
}

fs::path run_folder(const fs::path& out, const std::string& id) {
  return out / "runs" / id;
}

bool run_is_finished(const fs::path& out, const std::string& id) {
  std::error_code ec;
  return fs::is_directory(run_folder(out, id), ec);
}

bool run_folder_complete(const fs::path& out, const std::string& id) {
  const fs::path folder = run_folder(out, id);
  std::error_code ec;
  const auto size = fs::file_size(folder / "run.json", ec);
  if (ec || size == 0) return false;
  std::ifstream in(folder / "run.json", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const auto record = nlohmann::json::parse(text.str(), nullptr, false);
  if (record.is_discarded() || !record.is_object() || !record.contains("files") ||
      !record["files"].is_array())
    return false;
  for (const auto& name : record["files"]) {
    if (!name.is_string()) return false;
    const auto file_size = fs::file_size(folder / name.get<std::string>(), ec);
    if (ec || file_size == 0) return false;
  }
  return true;
}

void remove_run_folder(const fs::path& out, const std::string& id) {
  const fs::path aside =
      out / "runs" /
      (temporary_marker + id + "-" + host_name() + "-" + std::to_string(::getpid()) + "-damaged");
  std::error_code ec;
  fs::rename(run_folder(out, id), aside, ec);
  if (ec)
    throw Error("cannot remove the damaged run folder " + quoted(run_folder(out, id)) + ": " +
                ec.message());
  fs::remove_all(aside, ec);
}

void check_study_folder(const Study& study, const fs::path& out, bool new_study) {
  check_output_folder(out);
  std::error_code ec;
  if (fs::exists(out / "runs", ec)) {
    if (!fs::is_directory(out / "runs", ec))
      throw Error("the output folder " + quoted(out) + " holds a file \"runs\" that is not a " +
                  "folder of runs");
    check_output_folder(out / "runs");
  }
  const fs::path manifest = out / "study.json";
  if (!fs::exists(manifest, ec)) return;
  check_output_file(manifest);
  if (new_study) return;
  const Json old = read_manifest(manifest);
  const std::string old_name = old["name"].get<std::string>();
  if (old_name != study.name)
    throw Error("the output folder " + quoted(out) + " holds the study \"" + old_name +
                "\", not \"" + study.name +
                "\": choose another folder, or start a new study there "
                "(StudyRunSettings::new_study)");
  const std::string old_resolved = nlohmann::json(old["resolved"]).dump();
  const std::string new_resolved = nlohmann::json::parse(study.resolved_json).dump();
  if (old_resolved == new_resolved) return;
  const auto difference = first_difference(old_resolved, new_resolved);
  throw Error("the output folder " + quoted(out) + " holds the study \"" + study.name +
              "\" as it was before the experiment changed (" +
              difference.value_or("the resolved experiment differs") +
              "): finished runs stay valid only for an unchanged experiment; choose another "
              "folder, or start a new study there (StudyRunSettings::new_study)");
}

void open_study_folder(const Study& study, const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec)
    throw Error("cannot create the output folder " + quoted(out / "runs") + ": " + ec.message());
  const fs::path manifest = out / "study.json";
  const std::string content = study_manifest_json(study);
  bool write = !fs::exists(manifest, ec);
  if (!write) {
    // Kept as it is when it describes the same study (a shard started from another folder
    // names the experiment file otherwise): every shard leaves the same bytes.
    const Json old = read_manifest(manifest);
    write = old["name"] != study.name || nlohmann::json(old["resolved"]).dump() !=
                                             nlohmann::json::parse(study.resolved_json).dump();
  }
  if (write) write_file_atomically(manifest, [&](std::ostream& o) { o << content; });
  remove_stale_run_temporaries(out);
}

std::size_t remove_stale_run_temporaries(const fs::path& out) {
  const std::string here = host_name();
  std::size_t removed = 0;
  std::error_code ec;
  fs::directory_iterator it(out / "runs", ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    std::string host;
    long pid = 0;
    if (!parse_temporary(it->path().filename().string(), host, pid)) continue;
    if (!it->is_directory(ec) || it->is_symlink(ec)) continue;
    const bool dead = host == here ? pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 &&
                                         errno == ESRCH
                                   : older_than(it->path(), std::chrono::hours(24));
    if (!dead) continue;
    std::error_code remove_error;
    fs::remove_all(it->path(), remove_error);
    if (!remove_error) ++removed;
  }
  return removed;
}

namespace {

void write_new_file(const fs::path& file, const std::string& content, bool sync) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot create " + quoted(file) + ": " + errno_text(errno));
  std::size_t written = 0;
  int error = 0;
  while (written < content.size() && error == 0) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      error = n < 0 ? errno : EIO;
    else
      written += static_cast<std::size_t>(n);
  }
  if (error == 0 && sync && ::fsync(fd) != 0 && errno != EINVAL) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) throw Error("cannot write " + quoted(file) + ": " + errno_text(error));
}

}  // namespace

bool publish_run(const fs::path& out, const std::string& id, const std::vector<RunFile>& files,
                 bool sync) {
  static std::atomic<unsigned long> counter{0};
  const fs::path runs = out / "runs";
  const fs::path temporary =
      runs / (temporary_marker + id + "-" + host_name() + "-" + std::to_string(::getpid()) + "-" +
              std::to_string(counter.fetch_add(1)));
  const fs::path target = runs / id;
  std::error_code ec;
  if (!fs::create_directory(temporary, ec) || ec)
    throw Error("cannot create " + quoted(temporary) + ": " +
                (ec ? ec.message() : std::string("it exists")));
  try {
    for (const RunFile& file : files) write_new_file(temporary / file.name, file.content, sync);
    if (sync) sync_path(temporary, true);
    if (::rename(temporary.c_str(), target.c_str()) != 0) {
      const int error = errno;
      // A folder of the same run is there: another process published it meanwhile, and since a
      // run's files depend on its settings alone, they are the same.
      if ((error == ENOTEMPTY || error == EEXIST) && fs::is_directory(target, ec)) {
        fs::remove_all(temporary, ec);
        return false;
      }
      throw Error("cannot publish the run folder " + quoted(target) + ": " + errno_text(error));
    }
    if (sync) sync_path(runs, true);
  } catch (...) {
    fs::remove_all(temporary, ec);
    throw;
  }
  return true;
}

}  // namespace rmdp::experiment
