#include "rmdp/0_base/base/program.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "rmdp/0_base/base/error.hpp"

extern char** environ;

namespace rmdp {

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
  // Standard error goes to an unnamed file, read once the program is done: a second pipe would
  // need both read at once.
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> errors(std::tmpfile(), &std::fclose);
  if (!errors) {
    ::posix_spawn_file_actions_destroy(&actions);
    throw Error(std::string("cannot create a file for the messages of ") + argv[0] + ": " +
                std::strerror(errno));
  }
  ::posix_spawn_file_actions_adddup2(&actions, ::fileno(errors.get()), STDERR_FILENO);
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
  std::rewind(errors.get());
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, errors.get())) > 0;)
    result.messages.append(buffer, n);
  // posix_spawnp may report a missing program only through the child's exit status 127.
  if (result.status == 127) return std::nullopt;
  return result;
}

}  // namespace rmdp
