#include "report_error.hpp"

#include <new>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/confinement/confinement.hpp"
#include "rmdp/2_front_end/domain/compiler.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/kb/engine.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"
#include "setting_flags.hpp"
#include "task_options.hpp"

namespace rmdp::cli {
namespace {

void print(std::ostream& err, std::string_view prefix, std::string_view message) {
  err << prefix << message;
  if (message.empty() || message.back() != '\n') err << '\n';
  err.flush();
}

bool starts_with_severity(std::string_view message) {
  return message.starts_with("error: ") || message.starts_with("warning: ");
}

}  // namespace

void report_current_exception(std::ostream& err) {
  try {
    throw;
  } catch (const domain::DomainError& e) {
    // FILE:LINE:COL: error: ... with the source line and a caret
    print(err, "", with_flag_names(e.what()));
  } catch (const domain::TaskParameterError& e) {
    print(err, "rmdp: error: ", task_flag_message(e));
  } catch (const dsl::SyntaxError& e) {
    print(err, "", e.what());
  } catch (const SettingsError& e) {
    print(err, "rmdp: error: ", settings_message(e.setting(), e.problem()));
  } catch (const transfer::PolicyFileError& e) {
    print(err, "rmdp: error: ", with_flag_names(e.what()));
  } catch (const confinement::Error& e) {
    print(err, "", e.what());  // "FILE: error: ..." from the confined compile
  } catch (const kb::Error& e) {
    // One diagnostic per line, located when Prolog knew where; "error: ..." otherwise.
    const std::string_view message = e.what();
    print(err, starts_with_severity(message) ? "rmdp: " : "", message);
  } catch (const std::bad_alloc&) {
    // "std::bad_alloc" names an internal, not the problem.
    print(err, "rmdp: error: ",
          "out of memory (the model, the results or a table is too large for this machine)");
  } catch (const std::length_error&) {
    print(err, "rmdp: error: ",
          "out of memory: a table would exceed the largest size this machine can address");
  } catch (const std::exception& e) {
    print(err, "rmdp: error: ", e.what());
  } catch (...) {
    print(err, "rmdp: error: ", "unknown exception");
  }
}

}  // namespace rmdp::cli
