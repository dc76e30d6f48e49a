#include "rmdp/0_base/base/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>
#include <ostream>
#include <set>
#include <streambuf>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rmdp/0_base/base/error.hpp"

namespace fs = std::filesystem;

namespace rmdp {
namespace {

constexpr const char* temporary_marker = ".rmdp.tmp-";

[[noreturn]] void fail(const fs::path& target, const std::string& reason) {
  throw rmdp::Error("cannot write \"" + target.string() + "\": " + reason);
}

std::string errno_text(int error) {
  return error != 0 ? std::strerror(error) : "I/O error";
}

fs::path folder_of(const fs::path& target) {
  const fs::path parent = target.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

/// Why an existing `target` must not be replaced, or "" when it is absent or a regular file.
std::string refusal(const fs::path& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) return errno == ENOENT ? "" : errno_text(errno);
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISLNK(st.st_mode))
    return "it is a symbolic link (rmdp replaces regular files only; name the file it points to)";
  if (S_ISDIR(st.st_mode)) return "it is a folder";
  if (S_ISFIFO(st.st_mode)) return "it is a FIFO, not a regular file";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "it is a device, not a regular file";
  return "it is not a regular file";
}

fs::path temporary_name(const fs::path& target) {
  // pid and a per-process counter: two threads (or processes) writing one target never share a
  // temporary, and the pid tells a later run whether the writer is still alive.
  static std::atomic<unsigned long> counter{0};
  return folder_of(target) / (temporary_prefix(target) + std::to_string(::getpid()) + "-" +
                              std::to_string(counter.fetch_add(1)));
}

/// Removes the temporaries of `target` whose writing process is gone (killed runs). Best effort:
/// anything unexpected (not ours, not a regular file, a live or unknown pid) is left alone.
void remove_stale_temporaries(const fs::path& target) {
  const std::string prefix = temporary_prefix(target);
  std::error_code ec;
  fs::directory_iterator it(folder_of(target), ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.starts_with(prefix)) continue;
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + name.size();
    long pid = 0;
    const auto [dash, error] = std::from_chars(first, last, pid);
    if (error != std::errc() || dash == first || dash == last || *dash != '-' || pid <= 0) continue;
    unsigned long serial = 0;
    const auto [end, serial_error] = std::from_chars(dash + 1, last, serial);
    if (serial_error != std::errc() || end != last || end == dash + 1) continue;
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid())
      continue;
    ::unlink(it->path().c_str());
  }
}

void sync_folder(const fs::path& target) {
  const fs::path folder = folder_of(target);
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(target, "cannot open its folder to flush it: " + errno_text(errno));
  const int synced = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  // EINVAL: the file system does not sync folders (the rename is then as durable as it gets).
  if (synced != 0 && error != EINVAL)
    fail(target, "cannot flush its folder to disk: " + errno_text(error));
}

/// An ostream buffer over a file descriptor; remembers the first write error.
class DescriptorBuffer : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd), buffer_(new char[size]) {
    setp(buffer_.get(), buffer_.get() + size);
  }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  static constexpr std::size_t size = 1 << 16;
  bool drain() {
    for (char* p = pbase(); p < pptr();) {
      const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? errno : EIO;
        return false;
      }
      p += n;
    }
    setp(buffer_.get(), buffer_.get() + size);
    return true;
  }
  int fd_;
  std::unique_ptr<char[]> buffer_;
  int error_ = 0;
};

/// A path (and descriptor) removed on destruction unless released; a member, so that it also
/// cleans up when the constructor of Temporary throws.
struct Owned {
  fs::path path;
  int fd = -1;
  Owned() = default;
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() {
    if (fd >= 0) ::close(fd);
    if (!path.empty()) ::unlink(path.c_str());
  }
};

/// A filled, fsync-ed temporary beside its target; removed unless renamed into place.
class Temporary {
 public:
  explicit Temporary(const FileToWrite& file) : target_(file.target) {
    if (const std::string why = refusal(target_); !why.empty()) fail(target_, why);
    remove_stale_temporaries(target_);
    const fs::path path = temporary_name(target_);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666);
    if (fd < 0) fail(target_, "cannot create \"" + path.string() + "\": " + errno_text(errno));
    temporary_.path = path;
    temporary_.fd = fd;
    DescriptorBuffer buffer(fd);
    std::ostream out(&buffer);
    errno = 0;
    file.write(out);
    out.flush();
    if (!out)
      fail(target_, "write error on \"" + path.string() + "\": " + errno_text(buffer.error()));
    // On disk before the rename: after a crash the target is the old file or the whole new one.
    if (::fsync(fd) != 0)
      fail(target_, "cannot flush \"" + path.string() + "\" to disk: " + errno_text(errno));
    temporary_.fd = -1;
    const int closed = ::close(fd);
    if (closed != 0) fail(target_, "cannot close \"" + path.string() + "\": " + errno_text(errno));
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;

  void rename_into_place() {
    // Checked again: the target may have been replaced by something special since the start.
    if (const std::string why = refusal(target_); !why.empty()) fail(target_, why);
    if (::rename(temporary_.path.c_str(), target_.c_str()) != 0)
      fail(target_,
           "cannot rename \"" + temporary_.path.string() + "\" to it: " + errno_text(errno));
    temporary_.path.clear();
  }
  const fs::path& target() const { return target_; }

 private:
  fs::path target_;
  Owned temporary_;
};

void sync_folders(const std::vector<std::unique_ptr<Temporary>>& files, std::size_t count) {
  std::set<fs::path> done;
  for (std::size_t i = 0; i < count; ++i)
    if (done.insert(folder_of(files[i]->target())).second) sync_folder(files[i]->target());
}

void check_name(const fs::path& target) {
  if (target.empty()) throw rmdp::Error("the output path is empty");
  if (!target.has_filename() || target.filename() == "." || target.filename() == "..")
    fail(target, "it names a folder, not a file");
}

/// Creates and removes a file in `folder`: the only reliable test (permissions, read-only file
/// systems, /proc, root's overrides) that outputs can be created there.
std::string probe(const fs::path& folder) {
  remove_stale_temporaries(folder / "probe");
  const fs::path p = temporary_name(folder / "probe");
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) return errno_text(errno);
  ::close(fd);
  ::unlink(p.c_str());
  return "";
}

}  // namespace

std::string temporary_prefix(const fs::path& target) {
  return target.filename().string() + temporary_marker;
}

void check_output_file(const fs::path& target) {
  check_name(target);
  if (const std::string why = refusal(target); !why.empty()) fail(target, why);
  const fs::path folder = folder_of(target);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    fail(target, errno == ENOENT ? "the folder \"" + folder.string() + "\" does not exist"
                                 : errno_text(errno));
  if (!S_ISDIR(st.st_mode)) fail(target, "\"" + folder.string() + "\" is not a folder");
  if (const std::string why = probe(folder); !why.empty())
    fail(target, "cannot create files in \"" + folder.string() + "\": " + why);
}

void check_output_folder(const fs::path& dir) {
  if (dir.empty()) throw rmdp::Error("the output path is empty");
  const auto folder_fail = [&](const std::string& reason) {
    throw rmdp::Error("cannot write into the folder \"" + dir.string() + "\": " + reason);
  };
  fs::path existing = dir;
  struct stat st {};
  while (::stat(existing.c_str(), &st) != 0) {
    if (errno != ENOENT && errno != ENOTDIR) folder_fail(errno_text(errno));
    // Missing: the nearest existing ancestor must let us create the rest.
    fs::path parent = existing.parent_path();
    if (parent == existing || parent.empty())
      parent = existing.is_absolute() ? existing.root_path() : fs::path(".");
    if (parent == existing) folder_fail("no existing ancestor");
    existing = parent;
  }
  if (!S_ISDIR(st.st_mode))
    folder_fail(existing == dir ? "it is not a folder"
                                : "\"" + existing.string() + "\" is not a folder");
  if (const std::string why = probe(existing); !why.empty())
    folder_fail("cannot create files in \"" + existing.string() + "\": " + why);
}

void write_file_atomically(const fs::path& target, const FileWriter& write) {
  check_name(target);
  Temporary file(FileToWrite{target, write});
  file.rename_into_place();
  sync_folder(target);
}

void write_files_together(const std::vector<FileToWrite>& files) {
  if (files.empty()) return;
  for (const FileToWrite& f : files) check_name(f.target);
  std::vector<std::unique_ptr<Temporary>> written;
  written.reserve(files.size());
  for (const FileToWrite& f : files) written.push_back(std::make_unique<Temporary>(f));

  // The old commit record goes first: from here until the new one is in place, no record stands
  // next to files it does not describe.
  const fs::path& record = files.back().target;
  if (::unlink(record.c_str()) != 0 && errno != ENOENT)
    fail(record, "cannot remove the previous version: " + errno_text(errno));
  sync_folder(record);
  const std::size_t others = written.size() - 1;
  for (std::size_t i = 0; i < others; ++i) written[i]->rename_into_place();
  // The others are durable before the record is renamed, so that after a crash too a record
  // implies its files.
  sync_folders(written, others);
  written.back()->rename_into_place();
  sync_folder(record);
}

}  // namespace rmdp
