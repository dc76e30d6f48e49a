#pragma once
// Library exceptions. Every error raised for bad input (a domain file, a model, a policy file)
// derives from rmdp::Error, so that a command line or an embedding program can catch one type and
// print what() verbatim. Programming errors (a parameter out of range given to a setter, an action
// outside A^s) throw std::invalid_argument, as the standard library does. A long call that its
// caller asked to stop throws rmdp::Stopped.

#include <stdexcept>
#include <string>
#include <utility>

namespace rmdp {

/// Base of every exception thrown by rmdp for bad input or an inconsistent model.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Settings a library call cannot use: a value out of range, an unknown name. The setting is named
/// as its settings object spells it (`ExperimentSettings::episodes`), never as a command-line flag;
/// an application maps that name back to what its user typed (a flag, a key of a file).
class SettingsError : public Error {
 public:
  /// what() is "SETTING PROBLEM", e.g. "ExperimentSettings::episodes must be at least 1, got 0".
  SettingsError(std::string setting, std::string problem)
      : Error(setting + " " + problem),
        setting_(std::move(setting)),
        problem_(std::move(problem)) {}
  /// `Struct::field`, as declared in the settings' header.
  const std::string& setting() const { return setting_; }
  /// What is wrong with its value, starting lower-case: "must be at least 1, got 0".
  const std::string& problem() const { return problem_; }

 private:
  std::string setting_;
  std::string problem_;
};

/// Work that ended early because the caller's stop callback asked it to; what() says which work
/// stopped and where it was (`compilation stopped after 12,345 states`).
class Stopped : public Error {
 public:
  using Error::Error;
};

}  // namespace rmdp
