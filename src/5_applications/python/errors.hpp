#pragma once
// The exceptions of the Python module: a small hierarchy under rmdp.Error, one class per kind of
// bad input the library reports, each raised with the library's message unchanged (file:line:col
// where the library gives one). The translation is registered once, for every binding.

#include <pybind11/pybind11.h>

#include <string>

namespace rmdp::python {

/// Creates rmdp.Error and its subclasses in `m` and registers the translation of the library's
/// exceptions into them (docs/python.md, "Errors"): rmdp::SettingsError becomes rmdp.SettingsError
/// (also a ValueError) naming the keyword argument, not the C++ field.
void bind_errors(pybind11::module_& m);

/// Raises rmdp.InvalidActionError (also a ValueError) with `message`: an action outside the
/// allowed set of the current state.
[[noreturn]] void raise_invalid_action(const std::string& message);

/// Raises FileNotFoundError naming `path` unless a file or folder of that name exists: Python
/// programs expect that type for a missing file, before the library would report it as rmdp.Error.
void require_existing(const std::string& path);

/// The keyword argument a setting of the library is given by in Python: the field name after the
/// last "::" (`ExperimentSettings::episodes` -> `episodes`), since the bindings' keywords are the
/// settings' field names.
std::string keyword_of_setting(const std::string& setting);

}  // namespace rmdp::python
