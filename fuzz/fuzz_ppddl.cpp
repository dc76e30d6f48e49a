// Fuzz target over the PPDDL front end: text -> ppddl::lower_text -> dsl::print -> parse_text,
// and domain::check of the lowered tree.
//
// The input is one in-memory text holding the domain and its problem: lower_text reads no file.
// Errors the front end reports (rmdp::Error and its subclasses) are the expected outcome of bad
// input. A lowered tree that prints must parse back: an error there escapes, and is a finding, as
// is anything else (a crash, a sanitizer report, another exception).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/dsl/printer.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rmdp::dsl::ast::File file;
  std::string printed;
  try {
    file = rmdp::ppddl::lower_text(text, "fuzz-input.pddl", "", "");
    printed = rmdp::dsl::print(file);
  } catch (const rmdp::Error&) {
    return 0;  // a diagnosed error: what bad input must produce
  }
  (void)rmdp::dsl::parse_text(printed, "printed.rmdp");
  try {
    (void)rmdp::domain::check(file);
  } catch (const rmdp::Error&) {
  }
  return 0;
}
