// write_file_atomically and write_files_together: the target appears complete or not at all, no
// temporary remains, special files are never replaced, stale temporaries of dead writers are
// removed, and a set's commit record never stands next to another set's files.

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"

namespace fs = std::filesystem;
using rmdp::check_output_file;
using rmdp::check_output_folder;
using rmdp::write_file_atomically;
using rmdp::write_files_together;

namespace {

struct TemporaryFolder {
  fs::path path;
  TemporaryFolder() {
    path = fs::temp_directory_path() / ("rmdp-test-cli-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(path), fs::directory_iterator()));
  }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("write_file_atomically writes and replaces a file", "[core][file]") {
  TemporaryFolder dir;
  const fs::path target = dir.path / "model.json";
  write_file_atomically(target, [](std::ostream& out) { out << "first"; });
  CHECK(read(target) == "first");
  write_file_atomically(target, [](std::ostream& out) { out << "second"; });
  CHECK(read(target) == "second");
  CHECK(dir.entries() == 1);
}

TEST_CASE("write_file_atomically leaves the target untouched when writing fails", "[core][file]") {
  TemporaryFolder dir;
  const fs::path target = dir.path / "model.json";
  write_file_atomically(target, [](std::ostream& out) { out << "old"; });

  SECTION("the writer throws") {
    CHECK_THROWS_WITH(write_file_atomically(target,
                                            [](std::ostream& out) {
                                              out << "partial";
                                              throw std::runtime_error("boom");
                                            }),
                      "boom");
  }
  SECTION("the stream fails") {
    CHECK_THROWS_AS(write_file_atomically(target,
                                          [](std::ostream& out) {
                                            out << "partial";
                                            out.setstate(std::ios::badbit);
                                          }),
                    rmdp::Error);
  }
  CHECK(read(target) == "old");
  CHECK(dir.entries() == 1);  // no temporary left
}

TEST_CASE("write_file_atomically fails cleanly in a missing folder or onto a folder",
          "[core][file]") {
  TemporaryFolder dir;
  const fs::path missing = dir.path / "no-such-dir" / "model.json";
  try {
    write_file_atomically(missing, [](std::ostream& out) { out << "x"; });
    FAIL("no exception");
  } catch (const rmdp::Error& e) {
    const std::string message = e.what();
    CHECK(message.starts_with("cannot write \"" + missing.string() + "\": cannot create \""));
    CHECK(message.ends_with(": No such file or directory"));
  }
  try {
    check_output_file(missing);
    FAIL("no exception");
  } catch (const rmdp::Error& e) {
    CHECK(std::string(e.what()) == "cannot write \"" + missing.string() + "\": the folder \"" +
                                       missing.parent_path().string() + "\" does not exist");
  }
  CHECK_FALSE(fs::exists(missing));

  fs::create_directory(dir.path / "sub");
  CHECK_THROWS_AS(write_file_atomically(dir.path / "sub", [](std::ostream& out) { out << "x"; }),
                  rmdp::Error);
  CHECK(fs::is_directory(dir.path / "sub"));
  CHECK(dir.entries() == 1);
}

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const rmdp::Error& e) {
    return e.what();
  }
  return "(no exception)";
}

/// The pid of a process that has ended (and been reaped): no process has it, for now.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

}  // namespace

TEST_CASE("write_file_atomically refuses links, FIFOs and devices instead of replacing them",
          "[core][file]") {
  TemporaryFolder dir;
  const fs::path file = dir.path / "real.json";
  write_file_atomically(file, [](std::ostream& out) { out << "kept"; });

  const fs::path link = dir.path / "link.json";
  fs::create_symlink(file, link);
  const std::string link_message =
      message_of([&] { write_file_atomically(link, [](std::ostream& out) { out << "x"; }); });
  CHECK(link_message.starts_with("cannot write \"" + link.string() + "\": it is a symbolic link"));
  CHECK(fs::is_symlink(link));
  CHECK(read(file) == "kept");
  CHECK(message_of([&] { check_output_file(link); }) == link_message);

  const fs::path fifo = dir.path / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(message_of([&] { write_file_atomically(fifo, [](std::ostream& out) { out << "x"; }); }) ==
        "cannot write \"" + fifo.string() + "\": it is a FIFO, not a regular file");
  CHECK(fs::is_fifo(fifo));
  CHECK(message_of([&] { check_output_file(fifo); }).ends_with("it is a FIFO, not a regular file"));

  // Only checked, never written: as root a regression would replace the machine's /dev/null.
  CHECK(message_of([] { check_output_file("/dev/null"); }) ==
        "cannot write \"/dev/null\": it is a device, not a regular file");
  CHECK(dir.entries() == 3);  // no temporary left
}

TEST_CASE("check_output_file and check_output_folder catch bad outputs before any work",
          "[core][file]") {
  TemporaryFolder dir;
  CHECK(message_of([] { check_output_file(""); }) == "the output path is empty");
  CHECK(message_of([] { check_output_folder(""); }) == "the output path is empty");
  CHECK(message_of([&] {
          check_output_file(dir.path / "sub/");
        }).ends_with("it names a folder, not a file"));
  check_output_file(dir.path / "new.json");  // absent in an existing folder: fine
  CHECK_FALSE(fs::exists(dir.path / "new.json"));

  check_output_folder(dir.path / "a" / "b");  // created later by the writer; nothing created now
  CHECK_FALSE(fs::exists(dir.path / "a"));
  write_file_atomically(dir.path / "plain", [](std::ostream& out) { out << "x"; });
  CHECK(
      message_of([&] { check_output_folder(dir.path / "plain"); }).ends_with("it is not a folder"));
  CHECK(message_of([&] {
          check_output_folder(dir.path / "plain" / "x");
        }).ends_with("\"" + (dir.path / "plain").string() + "\" is not a folder"));
  // /proc refuses new files even to root, which access(2) would not show.
  CHECK(
      message_of([] { check_output_folder("/proc/rmdp-no"); })
          .starts_with(
              "cannot write into the folder \"/proc/rmdp-no\": cannot create files in \"/proc\""));
  CHECK(message_of([] {
          check_output_file("/proc/rmdp-no.json");
        }).starts_with("cannot write \"/proc/rmdp-no.json\": cannot create files in \"/proc\""));
  CHECK(dir.entries() == 1);  // the probes leave nothing
}

TEST_CASE("write_file_atomically removes the temporaries of dead writers only", "[core][file]") {
  TemporaryFolder dir;
  const fs::path target = dir.path / "episodes.csv";
  const std::string prefix = rmdp::temporary_prefix(target);
  CHECK(prefix == "episodes.csv.rmdp.tmp-");
  const fs::path stale = dir.path / (prefix + std::to_string(dead_pid()) + "-3");
  const fs::path alive =
      dir.path / (prefix + std::to_string(::getppid()) + "-0");  // our parent lives
  const fs::path other =
      dir.path / ("summary.json.rmdp.tmp-" + std::to_string(dead_pid()) + "-0");  // another target
  for (const fs::path& p : {stale, alive, other})
    write_file_atomically(p, [](std::ostream& out) { out << "left over"; });
  REQUIRE(dir.entries() == 3);

  write_file_atomically(target, [](std::ostream& out) { out << "new"; });
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(alive));
  CHECK(fs::exists(other));
  CHECK(read(target) == "new");
}

TEST_CASE("write_files_together: the commit record only stands next to its own files",
          "[core][file]") {
  TemporaryFolder dir;
  const fs::path csv = dir.path / "episodes.csv";
  const fs::path summary = dir.path / "summary.json";
  const auto set = [&](const std::string& id, const std::function<void()>& while_writing = {}) {
    return std::vector<rmdp::FileToWrite>{{csv, [id](std::ostream& out) { out << "csv " << id; }},
                                          {summary, [id, while_writing](std::ostream& out) {
                                             if (while_writing) while_writing();
                                             out << "summary " << id;
                                           }}};
  };
  write_files_together(set("1"));
  CHECK(read(csv) == "csv 1");
  CHECK(read(summary) == "summary 1");

  SECTION("a failure while writing changes nothing") {
    CHECK_THROWS_WITH(write_files_together(set("2", [] { throw std::runtime_error("killed"); })),
                      "killed");
    CHECK(read(csv) == "csv 1");
    CHECK(read(summary) == "summary 1");
    CHECK(dir.entries() == 2);
  }
  SECTION("a failure between the renames leaves no commit record") {
    // The CSV's target becomes a folder after it was checked: its rename fails part way.
    const auto block = [&] {
      fs::remove(csv);
      fs::create_directories(csv / "inside");
    };
    CHECK_THROWS_AS(write_files_together(set("2", block)), rmdp::Error);
    CHECK_FALSE(fs::exists(summary));
    CHECK(dir.entries() == 1);  // the folder; both temporaries are gone
  }
  SECTION("a new set replaces both") {
    write_files_together(set("2"));
    CHECK(read(csv) == "csv 2");
    CHECK(read(summary) == "summary 2");
    CHECK(dir.entries() == 2);
  }
}
