#pragma once

#include "rmdp/1_model/model/task.hpp"
#include "rmdp/3_abstraction/abstraction/abstraction.hpp"

namespace rmdp::abstraction {

/// Abstracts `task.model` over the task's observed predicates (model::Task::observed). The task
/// must outlive the abstraction.
inline Abstraction abstract_task(const model::Task& task,
                                 const AbstractionSettings& settings = {}) {
  return Abstraction(task.model, task.observed, settings);
}
Abstraction abstract_task(model::Task&&, const AbstractionSettings& = {}) = delete;

}  // namespace rmdp::abstraction
