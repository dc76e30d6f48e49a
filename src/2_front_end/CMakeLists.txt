# Layer front end: text (or a specification) in, a model::Task out.

# Grid worlds made from an ASCII map, for examples, tests and benchmarks.
rmdp_add_library(gridworld LAYER front_end
  SOURCES gridworld/gridworld.cpp
  DEPENDS rmdp::model)

# The Spirit X3 parser of the relational DSL and its Spirit-free AST.
rmdp_add_library(dsl LAYER front_end
  SOURCES dsl/parser.cpp dsl/source.cpp dsl/ast.cpp dsl/files.cpp dsl/printer.cpp
  DEPENDS rmdp::base)

# The PPDDL front end: a Spirit X3 reader of PPDDL lowered into the DSL's syntax tree.
rmdp_add_library(ppddl LAYER front_end
  SOURCES ppddl/parser.cpp ppddl/source.cpp ppddl/reader.cpp ppddl/expressions.cpp ppddl/formulas.cpp
          ppddl/lowering.cpp ppddl/ppddl.cpp
  PEERS dsl
  DEPENDS rmdp::base rmdp::dsl)

# The embedded SWI-Prolog engine. Its Prolog half (kb/kb_runtime.pl) is compiled in as a string.
set(RMDP_KB_RUNTIME_PL "${CMAKE_CURRENT_SOURCE_DIR}/kb/kb_runtime.pl")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${RMDP_KB_RUNTIME_PL}")
file(READ "${RMDP_KB_RUNTIME_PL}" _rmdp_kb_runtime)
string(FIND "${_rmdp_kb_runtime}" ")__rmdp_pl__" _rmdp_kb_bad)
if(NOT _rmdp_kb_bad EQUAL -1)
  message(FATAL_ERROR "kb_runtime.pl must not contain the raw-string delimiter )__rmdp_pl__")
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/generated/kb_runtime_pl.inc.tmp"
     "R\"__rmdp_pl__(${_rmdp_kb_runtime})__rmdp_pl__\"\n")
file(COPY_FILE "${CMAKE_CURRENT_BINARY_DIR}/generated/kb_runtime_pl.inc.tmp"
     "${CMAKE_CURRENT_BINARY_DIR}/generated/kb_runtime_pl.inc" ONLY_IF_DIFFERENT)
rmdp_add_library(kb LAYER front_end
  SOURCES kb/engine.cpp kb/engine_impl.cpp kb/prepared_query.cpp kb/state_query.cpp
          kb/watchdog.cpp kb/nesting.cpp kb/conversion.cpp kb/diagnostics.cpp kb/terms.cpp
          kb/error.cpp kb/value.cpp kb/options.cpp kb/parallel.cpp
          kb/worker_pool.cpp
  DEPENDS rmdp::base
  PRIVATE_DEPENDS swipl::libswipl Threads::Threads)
target_include_directories(rmdp_kb PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_compile_definitions(rmdp_kb PRIVATE RMDP_SWIPL_EXECUTABLE="${SWIPL_EXECUTABLE}")

# Checked domains and their compilation into tasks (in-process, or confined in a child).
rmdp_add_library(domain LAYER front_end
  SOURCES domain/domain.cpp domain/checker.cpp domain/checker_effects.cpp
          domain/checker_parameters.cpp domain/prolog_text.cpp
          domain/task_parameters.cpp domain/prolog_program.cpp domain/kb_messages.cpp
          domain/kb_symbols.cpp domain/state_space.cpp domain/state_expansion.cpp
          domain/state_expansion_effects.cpp domain/state_expansion_batch.cpp domain/state_expansion_lookups.cpp domain/effect_evaluation.cpp domain/parallel_search.cpp domain/compiler.cpp
          domain/reachability.cpp domain/task_codec.cpp domain/confined_compile.cpp
          domain/load_task.cpp domain/domain_file.cpp
  PEERS dsl kb ppddl
  DEPENDS rmdp::model rmdp::dsl rmdp::kb rmdp::ppddl rmdp::confinement)
