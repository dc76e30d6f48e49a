#pragma once
// The objects the Python module hands out, as C++ classes held by std::shared_ptr: a model is
// shared by the environments, abstractions and learners made from it, which keep it alive through
// their handle rather than by a reference that Python's garbage collector cannot see.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rmdp/2_front_end/domain/confined_compile.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

namespace rmdp::python {

/// A compiled task of a domain file (rmdp.Task): the model, its names, the observed predicates.
class Task {
 public:
  Task(domain::CompiledFile file, std::string path)
      : file_(std::move(file)), path_(std::move(path)) {}

  const model::Task& task() const { return file_.task; }
  const model::TabularRmdp& model() const { return file_.task.model; }
  const domain::CompiledFile& file() const { return file_; }
  /// The domain file it was compiled from.
  const std::string& path() const { return path_; }

 private:
  domain::CompiledFile file_;
  std::string path_;
};

using TaskHandle = std::shared_ptr<Task>;

/// The abstraction of a task (rmdp.Abstraction), which keeps its task alive.
class Abstraction {
 public:
  Abstraction(TaskHandle task, const abstraction::AbstractionSettings& settings)
      : task_(std::move(task)), abstraction_(task_->model(), task_->task().observed, settings) {}

  const TaskHandle& task() const { return task_; }
  const abstraction::Abstraction& abstraction() const { return abstraction_; }

 private:
  TaskHandle task_;  // declared first: the abstraction refers to its model
  abstraction::Abstraction abstraction_;
};

using AbstractionHandle = std::shared_ptr<Abstraction>;

}  // namespace rmdp::python
