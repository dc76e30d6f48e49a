// The shared flag validators: strict parsing, no NaN or infinities, no wrapping, short messages.

#include <cfloat>
#include <string>

#include <catch2/catch.hpp>

#include "flag_checks.hpp"
#include "rmdp/0_base/base/error.hpp"

using namespace rmdp::cli;

namespace {
std::string check(const CLI::Validator& v, std::string text) {
  return v(text);
}
}  // namespace

TEST_CASE("real_in accepts finite numbers in range and nothing else", "[cli][flags]") {
  const CLI::Validator unit = real_in(0.0, 1.0);
  for (const char* ok : {"0", "1", "0.5", "+0.25", "1e-3", "5E-1"}) CHECK(check(unit, ok).empty());
  CHECK(check(unit, "nan") == "expected a number in [0, 1], got nan");
  for (const char* bad : {"NaN", "-nan", "inf", "-inf", "infinity", "1e999", "1.5", "-0.1", "",
                          "0.5x", "0x1", " 1", "--1"})
    CHECK(check(unit, bad) == "expected a number in [0, 1], got " + std::string(bad));
  const CLI::Validator half_open = real_in(0.0, 1.0, End::closed, End::open);
  CHECK(check(half_open, "1") == "expected a number in [0, 1), got 1");
  CHECK(check(half_open, "0.999").empty());
  CHECK(check(real_in(0.001, 1e6), "nan") == "expected a number in [0.001, 1000000], got nan");
  // Whatever the bounds, the message stays short (DBL_MAX is not printed digit by digit).
  CHECK(check(real_in(-DBL_MAX, DBL_MAX), "inf") ==
        "expected a number in [-1.79769e+308, 1.79769e+308], got inf");
  CHECK(check(real_in(-1e12, 1e12), "-inf") == "expected a number in [-1e+12, 1e+12], got -inf");
}

TEST_CASE("count_in, seed_value and jobs_value take decimal digits only, without wrapping",
          "[cli][flags]") {
  const CLI::Validator positive = count_in(1);
  CHECK(check(positive, "1").empty());
  CHECK(check(positive, "18446744073709551615").empty());
  for (const char* bad : {"0", "-1", "+1", "1e3", "2.5", "18446744073709551616",
                          "100000000000000000000000", "", "0x10"})
    CHECK(check(positive, bad) ==
          "expected a whole number in [1, 2^64 - 1], got " + std::string(bad));
  CHECK(check(count_in(1, 100), "101") == "expected a whole number in [1, 100], got 101");
  CHECK(check(count_in(0), "0").empty());

  CHECK(check(seed_value(), "0").empty());
  CHECK(check(seed_value(), "18446744073709551615").empty());
  for (const char* bad : {"-1", "18446744073709551616", "100000000000000000000000", "1e23", ""})
    CHECK(check(seed_value(), bad) ==
          "expected a seed, a whole number in [0, 2^64 - 1], got " + std::string(bad));

  CHECK(check(jobs_value(), "256").empty());
  CHECK(check(jobs_value(), "257") == "at most 256 threads, got 257");
  CHECK(check(jobs_value(), "100000000000000000000000") ==
        "at most 256 threads, got 100000000000000000000000");
  CHECK(check(jobs_value(), "0") == "expected a number of threads in [1, 256], got 0");
  CHECK(check(jobs_value(), "-3") == "expected a number of threads in [1, 256], got -3");
  // A long value is cut in the message.
  CHECK(check(positive, std::string(100, '9')) ==
        "expected a whole number in [1, 2^64 - 1], got " + std::string(40, '9') + "...");
}

TEST_CASE("paths: empty ones are refused, sizes beyond the memory are refused with the estimate",
          "[cli][flags]") {
  CHECK(check(non_empty_path(), "") == "the path is empty");
  CHECK(check(non_empty_path(), "x").empty());
  CHECK_THROWS_WITH(check_output_file_flag("--output", "/dev/null"),
                    "--output: cannot write \"/dev/null\": it is a device, not a regular file");
  CHECK_THROWS_WITH(check_input_file_flag("--map", "/dev/zero"),
                    "--map: cannot read \"/dev/zero\": it is a device, not a regular file");
  CHECK_THROWS_WITH(check_input_file_flag("--map", "/no/such/file"),
                    "--map: cannot read \"/no/such/file\": it does not exist");
  CHECK_THROWS_WITH(check_input_file_flag("--reuse", "/"),
                    "--reuse: cannot read \"/\": it is a folder");
  CHECK_NOTHROW(check_input_file_flag("--map", "/proc/self/exe"));
  CHECK_THROWS_WITH(
      check_result_size("--runs", 100'000'000, "--episodes", 1'000'000'000'000, 88),
      Catch::StartsWith(
          "--runs 100000000 x --episodes 1000000000000: the results would take about 7.5 ZB "
          "(88 bytes per episode), more than the memory ("));
  CHECK_NOTHROW(check_result_size("--runs", 30, "--episodes", 1000, 88));
  CHECK(format_bytes(96) == "96 bytes");
  CHECK(format_bytes(1536) == "1.5 KB");
  CHECK(format_number(0.001) == "0.001");
  CHECK(format_number(1e6) == "1000000");
  CHECK(format_number(1e-4) == "0.0001");
}
