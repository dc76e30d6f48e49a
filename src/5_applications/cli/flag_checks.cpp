#include "flag_checks.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rmdp/0_base/base/atomic_file.hpp"
#include "rmdp/0_base/base/error.hpp"

namespace rmdp::cli {
namespace {

/// The value as shown in a message: long input is cut, so that a 10^6-digit argument does not
/// come back as a 10^6-digit message.
std::string shown(const std::string& text) {
  constexpr std::size_t limit = 40;
  return text.size() <= limit ? text : text.substr(0, limit) + "...";
}

bool parse_whole(const std::string& text, std::uint64_t& value, bool& too_large) {
  too_large = false;
  if (text.empty() || text.front() < '0' || text.front() > '9') return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (end != text.data() + text.size()) return false;
  if (error == std::errc::result_out_of_range) too_large = true;
  return error == std::errc() || too_large;
}

std::string whole_range(std::uint64_t low, std::uint64_t high) {
  if (high == UINT64_MAX)
    return low == 0 ? "[0, 2^64 - 1]" : "[" + std::to_string(low) + ", 2^64 - 1]";
  return "[" + std::to_string(low) + ", " + std::to_string(high) + "]";
}

}  // namespace

std::string format_number(double value) {
  char buffer[32];
  if (value == std::floor(value) && std::fabs(value) < 1e7) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%g", value);
  }
  return buffer;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB", "EB", "ZB", "YB"};
  std::size_t unit = 0;
  while (bytes >= 1024.0 && unit + 1 < std::size(units)) bytes /= 1024.0, ++unit;
  char buffer[48];
  if (unit == 0)
    std::snprintf(buffer, sizeof buffer, "%.0f bytes", bytes);
  else
    std::snprintf(buffer, sizeof buffer, "%.1f %s", bytes, units[unit]);
  return buffer;
}

CLI::Validator real_in(double low, double high, End low_end, End high_end) {
  const std::string range = std::string(low_end == End::open ? "(" : "[") + format_number(low) +
                            ", " + format_number(high) + (high_end == End::open ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::string_view digits = text;
        if (digits.starts_with('+')) digits.remove_prefix(1);
        double value = 0.0;
        const auto [end, error] =
            std::from_chars(digits.data(), digits.data() + digits.size(), value);
        const bool parsed = !digits.empty() && end == digits.data() + digits.size() &&
                            (error == std::errc() || error == std::errc::result_out_of_range);
        if (!parsed || !std::isfinite(value) || error == std::errc::result_out_of_range ||
            value < low || value > high || (low_end == End::open && value == low) ||
            (high_end == End::open && value == high))
          return "expected a number in " + range + ", got " + shown(text);
        return {};
      },
      range);
}

CLI::Validator count_in(std::uint64_t low, std::uint64_t high) {
  const std::string range = whole_range(low, high);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::uint64_t value = 0;
        bool too_large = false;
        if (!parse_whole(text, value, too_large) || too_large || value < low || value > high)
          return "expected a whole number in " + range + ", got " + shown(text);
        return {};
      },
      range);
}

CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        bool too_large = false;
        if (!parse_whole(text, value, too_large) || too_large)
          return "expected a seed, a whole number in [0, 2^64 - 1], got " + shown(text);
        return {};
      },
      "[0, 2^64 - 1]");
}

CLI::Validator jobs_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        bool too_large = false;
        const bool parsed = parse_whole(text, value, too_large);
        if (parsed && (too_large || value > max_jobs))
          return "at most " + std::to_string(max_jobs) + " threads, got " + shown(text);
        if (!parsed || value == 0)
          return "expected a number of threads in [1, " + std::to_string(max_jobs) + "], got " +
                 shown(text);
        return {};
      },
      "[1, " + std::to_string(max_jobs) + "]");
}

CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "the path is empty" : std::string();
      },
      "");
}

void check_output_file_flag(const std::string& flag, const std::filesystem::path& path) {
  try {
    check_output_file(path);
  } catch (const Error& e) {
    throw Error(flag + ": " + e.what());
  }
}

void check_output_folder_flag(const std::string& flag, const std::filesystem::path& dir) {
  try {
    check_output_folder(dir);
  } catch (const Error& e) {
    throw Error(flag + ": " + e.what());
  }
}

void check_input_file_flag(const std::string& flag, const std::filesystem::path& path) {
  const auto refuse = [&](const std::string& what) {
    throw Error(flag + ": cannot read \"" + path.string() + "\": " + what);
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    refuse(errno == ENOENT || errno == ENOTDIR ? "it does not exist" : std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    refuse(S_ISDIR(st.st_mode)                          ? "it is a folder"
           : S_ISFIFO(st.st_mode)                       ? "it is a FIFO, not a regular file"
           : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "it is a device, not a regular file"
                                                        : "it is not a regular file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse(std::strerror(errno));
  ::close(fd);
}

void check_result_size(const std::string& runs_flag, std::uint64_t runs,
                       const std::string& episodes_flag, std::uint64_t episodes,
                       std::size_t bytes_each) {
  const double need =
      static_cast<double>(runs) * static_cast<double>(episodes) * static_cast<double>(bytes_each);
  double have =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  struct rlimit limit {};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    have = std::min(have, static_cast<double>(limit.rlim_cur));
  if (have > 0 && need > have)
    throw Error(runs_flag + " " + std::to_string(runs) + " x " + episodes_flag + " " +
                std::to_string(episodes) + ": the results would take about " + format_bytes(need) +
                " (" + std::to_string(bytes_each) + " bytes per episode), more than the memory (" +
                format_bytes(have) + ")");
}

}  // namespace rmdp::cli
