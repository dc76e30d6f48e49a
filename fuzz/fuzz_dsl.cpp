// Fuzz target over the DSL front end: text -> parse_text -> check.
//
// The input is one in-memory source: parse_text does not touch the file system, so `include`
// items stay unresolved and no file outside the fuzzer's folder is ever read. Errors the front end
// reports (rmdp::Error and its subclasses) are the expected outcome of bad input; anything else
// (a crash, a sanitizer report, another exception) is a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const rmdp::dsl::ast::File file = rmdp::dsl::parse_text(text, "fuzz-input.rmdp");
    (void)rmdp::domain::check(file);
  } catch (const rmdp::Error&) {
    // A diagnosed error: what bad input must produce.
  }
  return 0;
}
