#include "rmdp/5_applications/experiment/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ostream>
#include <stdexcept>

#include "rmdp/0_base/base/atomic_file.hpp"

extern char** environ;

namespace rmdp::experiment {

std::string gnuplot_string(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\n' || c == '\r') throw std::invalid_argument("a newline in a gnuplot string");
    out += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return out + "'";
}

namespace {

// Closes a descriptor when it goes out of scope.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  void close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(std::string("waiting for a program: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

std::optional<ProgramOutput> run_program(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("run_program: no program");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0)
    throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  Descriptor read_end{ends[0]}, write_end{ends[1]};
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  ::posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_adddup2(&actions, write_end.fd, STDOUT_FILENO);
  pid_t pid = 0;
  const int error = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  ::posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return std::nullopt;
  write_end.close();  // the child holds the only write end: EOF when it exits
  ProgramOutput result;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(read_end.fd, buffer, sizeof buffer);
    if (n > 0) {
      result.output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      const int read_error = errno;
      wait_for(pid);
      throw Error(std::string("cannot read the output of ") + argv[0] + ": " +
                  std::strerror(read_error));
    }
  }
  result.status = wait_for(pid);
  // posix_spawnp may report a missing program only through the child's exit status 127.
  if (result.status == 127) return std::nullopt;
  return result;
}

bool gnuplot_available(const std::string& program) {
  const std::optional<ProgramOutput> version = run_program({program, "--version"});
  return version && version->status == 0;
}

void draw_gnuplot_figure(const std::string& program, const std::filesystem::path& script,
                         const std::string& format, const std::string& variables,
                         const std::filesystem::path& target) {
  const std::string assignments =
      "format=" + gnuplot_string(format) + (variables.empty() ? "" : "; " + variables);
  const std::optional<ProgramOutput> drawn =
      run_program({program, "-e", assignments, script.string()});
  if (!drawn) throw MissingGnuplot("gnuplot (\"" + program + "\") cannot be run");
  if (drawn->status != 0)
    throw Error("gnuplot failed on \"" + script.string() + "\" (exit status " +
                std::to_string(drawn->status) + "; its messages are above)");
  if (drawn->output.empty()) throw Error("gnuplot drew nothing from \"" + script.string() + "\"");
  write_file_atomically(target, [&](std::ostream& out) { out << drawn->output; });
}

}  // namespace rmdp::experiment
