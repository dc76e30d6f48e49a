#include "errors.hpp"

#include <filesystem>
#include <system_error>

#include "rmdp/0_base/base/error.hpp"
#include "rmdp/0_base/confinement/confinement.hpp"
#include "rmdp/1_model/model/model_error.hpp"
#include "rmdp/2_front_end/domain/domain.hpp"
#include "rmdp/2_front_end/dsl/parser.hpp"
#include "rmdp/2_front_end/kb/error.hpp"
#include "rmdp/3_abstraction/abstraction/settings.hpp"
#include "rmdp/5_applications/transfer/policy_record.hpp"

namespace py = pybind11;

namespace rmdp::python {
namespace {

// The classes, created once by bind_errors; they live as long as the module (which holds them).
struct ErrorClasses {
  PyObject* error = nullptr;
  PyObject* syntax = nullptr;
  PyObject* domain = nullptr;
  PyObject* task_parameter = nullptr;
  PyObject* knowledge_base = nullptr;
  PyObject* model = nullptr;
  PyObject* abstraction = nullptr;
  PyObject* policy_file = nullptr;
  PyObject* confinement = nullptr;
  PyObject* settings = nullptr;
  PyObject* invalid_action = nullptr;
};
ErrorClasses classes;

PyObject* make_class(py::module_& m, const char* name, const char* doc, PyObject* bases) {
  const std::string qualified = std::string("rmdp.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module takes a reference; ours is kept
  return type;
}

PyObject* subclass(py::module_& m, const char* name, const char* doc, PyObject* base,
                   PyObject* second_base = nullptr) {
  py::tuple bases = second_base == nullptr
                        ? py::make_tuple(py::handle(base))
                        : py::make_tuple(py::handle(base), py::handle(second_base));
  return make_class(m, name, doc, bases.ptr());
}

void raise(PyObject* type, const char* message) {
  PyErr_SetString(type, message);
}

// rmdp.SettingsError(message) with the attributes `setting` (the keyword) and `problem`.
void raise_settings_error(const SettingsError& e) {
  const std::string keyword = keyword_of_setting(e.setting());
  const std::string message = keyword + " " + e.problem();
  py::object instance = py::reinterpret_steal<py::object>(
      PyObject_CallFunction(classes.settings, "s", message.c_str()));
  if (!instance) throw py::error_already_set();
  instance.attr("setting") = keyword;
  instance.attr("problem") = e.problem();
  PyErr_SetObject(classes.settings, instance.ptr());
}

void translate(std::exception_ptr failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const SettingsError& e) {
    raise_settings_error(e);
  } catch (const dsl::SyntaxError& e) {
    raise(classes.syntax, e.what());
  } catch (const domain::TaskParameterError& e) {
    raise(classes.task_parameter, e.what());
  } catch (const domain::DomainError& e) {
    raise(classes.domain, e.what());
  } catch (const kb::Error& e) {
    raise(classes.knowledge_base, e.what());
  } catch (const model::ModelError& e) {
    raise(classes.model, e.what());
  } catch (const model::VocabularyError& e) {
    raise(classes.model, e.what());
  } catch (const abstraction::AbstractionError& e) {
    raise(classes.abstraction, e.what());
  } catch (const transfer::PolicyFileError& e) {
    raise(classes.policy_file, e.what());
  } catch (const confinement::Error& e) {
    raise(classes.confinement, e.what());
  } catch (const Error& e) {
    raise(classes.error, e.what());
  }
}

}  // namespace

void bind_errors(py::module_& m) {
  classes.error = make_class(m, "Error",
                             "Bad input or an inconsistent model, as the rmdp library reports it; "
                             "str() is the library's message.",
                             PyExc_Exception);
  classes.syntax = subclass(m, "DomainSyntaxError",
                            "A domain file that does not parse: the message names file:line:col.",
                            classes.error);
  classes.domain = subclass(m, "DomainError",
                            "A domain that parses but is not a valid domain (unknown names, "
                            "probabilities, a violated constraint), naming file:line:col.",
                            classes.error);
  classes.task_parameter = subclass(
      m, "TaskParameterError",
      "A task parameter that the domain does not declare, or a value that does not fit it.",
      classes.error, PyExc_ValueError);
  classes.knowledge_base = subclass(
      m, "KnowledgeBaseError",
      "The domain's Prolog knowledge base failed: a syntax error, a sandbox violation, a time or "
      "stack limit; the message names file:line.",
      classes.error);
  classes.model =
      subclass(m, "ModelError", "A compiled model that is not a valid RMDP (probabilities, goals).",
               classes.error);
  classes.abstraction =
      subclass(m, "AbstractionError",
               "An abstract state or action that does not parse, or a limit of the abstraction.",
               classes.error);
  classes.policy_file = subclass(
      m, "PolicyFileError",
      "An abstract policy file that cannot be read, written or used for this task.", classes.error);
  classes.confinement =
      subclass(m, "ConfinementError",
               "The confined child process that compiled a domain crashed or went past a limit.",
               classes.error);
  classes.settings = subclass(
      m, "SettingsError",
      "A keyword argument whose value cannot be used; `setting` names the keyword and `problem` "
      "says what is wrong.",
      classes.error, PyExc_ValueError);
  classes.invalid_action = subclass(m, "InvalidActionError",
                                    "An action outside the allowed actions of the current state.",
                                    classes.error, PyExc_ValueError);
  py::register_exception_translator(&translate);
}

void raise_invalid_action(const std::string& message) {
  PyErr_SetString(classes.invalid_action, message.c_str());
  throw py::error_already_set();
}

void require_existing(const std::string& path) {
  std::error_code error;
  if (std::filesystem::exists(path, error)) return;
  py::object exception =
      py::module_::import("builtins")
          .attr("FileNotFoundError")(ENOENT, std::string("no such file: ") + path, path);
  PyErr_SetObject(PyExc_FileNotFoundError, exception.ptr());
  throw py::error_already_set();
}

std::string keyword_of_setting(const std::string& setting) {
  const std::size_t colon = setting.rfind("::");
  return colon == std::string::npos ? setting : setting.substr(colon + 2);
}

}  // namespace rmdp::python
