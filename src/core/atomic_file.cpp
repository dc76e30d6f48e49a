#include "rmdp/core/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

#include "rmdp/core/error.hpp"

namespace rmdp::core {
namespace {

[[noreturn]] void fail(const std::filesystem::path& target, const std::string& reason) {
  throw rmdp::Error("cannot write \"" + target.string() + "\": " + reason);
}

std::string errno_text(int error) {
  return error != 0 ? std::strerror(error) : "I/O error";
}

}  // namespace

void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write) {
  std::filesystem::path temporary = target;
  // pid and a per-process counter: two threads (or processes) writing one target never share a
  // temporary, and the last rename wins whole.
  static std::atomic<unsigned long> counter{0};
  temporary += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));

  errno = 0;
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) fail(target, "cannot create \"" + temporary.string() + "\": " + errno_text(errno));

  try {
    errno = 0;
    write(out);
    out.flush();
    if (!out) fail(target, "write error on \"" + temporary.string() + "\": " + errno_text(errno));
    errno = 0;
    out.close();
    if (out.fail())
      fail(target, "cannot close \"" + temporary.string() + "\": " + errno_text(errno));
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec) fail(target, "cannot rename \"" + temporary.string() + "\" to it: " + ec.message());
  } catch (...) {
    if (out.is_open()) out.close();
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace rmdp::core
