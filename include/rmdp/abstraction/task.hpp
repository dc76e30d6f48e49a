#pragma once
// The abstraction of a compiled domain task (header only: link rmdp::domain for CompiledTask).

#include "rmdp/abstraction/abstraction.hpp"
#include "rmdp/domain/compiler.hpp"

namespace rmdp::abstraction {

/// Abstracts `task.model` over the task's observed predicates (CompiledTask::observed). The task
/// must outlive the abstraction.
inline Abstraction abstract_task(const domain::CompiledTask& task,
                                 const AbstractionSettings& settings = {}) {
  return Abstraction(task.model, task.observed, settings);
}
Abstraction abstract_task(domain::CompiledTask&&, const AbstractionSettings& = {}) = delete;

}  // namespace rmdp::abstraction
