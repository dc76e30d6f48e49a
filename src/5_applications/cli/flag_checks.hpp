#pragma once
// The checks of every numeric and path flag of the rmdp program and of the example programs, in
// one place so that they agree: strict parsing (no NaN, infinities, signs on counts, wrapping or
// saturation), short range messages, and output and input paths checked before any work starts.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

namespace rmdp::cli {

/// At most this many threads (--jobs): beyond it threads only cost memory, and the system refuses
/// them long before the counter runs out ("Resource temporarily unavailable").
inline constexpr std::size_t max_jobs = 256;

enum class End { closed, open };

/// A finite real in [low, high] (either end open with End::open); NaN, infinities and trailing
/// text are refused: "expected a number in [0, 1], got nan".
CLI::Validator real_in(double low, double high, End low_end = End::closed,
                       End high_end = End::closed);

/// A whole number in [low, high] written in decimal digits: no sign, exponent or fraction, and no
/// silent wrapping or saturation ("-1", "1e3" and 2^64 are refused).
CLI::Validator count_in(std::uint64_t low, std::uint64_t high = UINT64_MAX);

/// A seed: a whole number in [0, 2^64 - 1].
CLI::Validator seed_value();

/// A thread count in [1, max_jobs].
CLI::Validator jobs_value();

/// A path that is not empty (`--output ''` is an error, not "no output").
CLI::Validator non_empty_path();

/// Throws rmdp::Error `FLAG: cannot write "PATH": REASON` unless `path` can be written as an output
/// file (check_output_file).
void check_output_file_flag(const std::string& flag, const std::filesystem::path& path);

/// The same for an output folder (check_output_folder).
void check_output_folder_flag(const std::string& flag, const std::filesystem::path& dir);

/// Throws rmdp::Error `FLAG: cannot read "PATH": REASON` unless `path` is a regular file this
/// process can open for reading: a missing file ("it does not exist"), one it may not read, and a
/// FIFO, a device or a folder (which would block or never end) are refused before any work, in
/// terms of the flag that named them (an error in an input: exit 1).
void check_input_file_flag(const std::string& flag, const std::filesystem::path& path);

/// Throws rmdp::Error unless runs x episodes episode records (`bytes_each` bytes) fit in this
/// machine's memory, naming the two flags and the estimate:
/// "--runs 100000000 x --episodes 1000: the results would take about 8.8 TB, more than the memory
/// (7.8 GB)".
void check_result_size(const std::string& runs_flag, std::uint64_t runs,
                       const std::string& episodes_flag, std::uint64_t episodes,
                       std::size_t bytes_each);

/// "8.8 TB", "512 MB", "96 bytes".
std::string format_bytes(double bytes);

/// A bound as people write it: "0.001", "1000000", "1e+12".
std::string format_number(double value);

}  // namespace rmdp::cli
