#include "rmdp/2_front_end/domain/domain_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/ppddl/ppddl.hpp"

namespace rmdp::domain {
namespace {

std::string shortest(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

bool is_ppddl_file(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".pddl" || extension == ".ppddl";
}

void validate(const PpddlInputs& inputs, const std::string& path) {
  if (!is_ppddl_file(path)) {
    const std::string only = "is only for a PPDDL domain (.pddl, .ppddl), not " + path;
    if (!inputs.problem_file.empty()) throw SettingsError("PpddlInputs::problem_file", only);
    if (!inputs.problem_name.empty()) throw SettingsError("PpddlInputs::problem_name", only);
    if (inputs.discount)
      throw SettingsError("PpddlInputs::discount", only + ", which states its own discount");
    if (inputs.horizon)
      throw SettingsError("PpddlInputs::horizon", only + ", which states its own horizon");
    return;
  }
  if (inputs.discount && !(*inputs.discount >= 0.0 && *inputs.discount < 1.0))
    throw SettingsError("PpddlInputs::discount",
                        "must be in [0, 1), got " + shortest(*inputs.discount));
  if (inputs.horizon && *inputs.horizon < 1)
    throw SettingsError("PpddlInputs::horizon", "must be at least 1, got 0");
}

dsl::ast::File read_domain_file(const std::string& path, const PpddlInputs& inputs) {
  validate(inputs, path);
  if (!is_ppddl_file(path)) return dsl::parse_file(path);
  ppddl::LoweringSettings lowering;
  lowering.discount = inputs.discount;
  lowering.horizon = inputs.horizon;
  lowering.problem = inputs.problem_name;
  return ppddl::load(path, inputs.problem_file, lowering);
}

Domain load_domain(const std::string& path, const PpddlInputs& inputs, const TaskAssignment& task) {
  return check(read_domain_file(path, inputs), task);
}

}  // namespace rmdp::domain
