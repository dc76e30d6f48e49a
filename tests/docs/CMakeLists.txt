# The docs that run (docs/architecture.md, "How the docs are tested"): scripts/check_docs.py checks
# the code fences of README.md and docs/*.md, runs their ```console and ```sh blocks against the
# rmdp of this build, and extracts their ```cpp blocks, which docs.cpp compiles.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: the docs tests (docs.*) are skipped")
  return()
endif()

set(checker "${PROJECT_SOURCE_DIR}/scripts/check_docs.py")
file(GLOB_RECURSE docs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md")
list(PREPEND docs "${PROJECT_SOURCE_DIR}/README.md")
# A change of a markdown file re-extracts its C++ at the next build.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${docs} "${checker}")

add_test(NAME docs.fences COMMAND Python3::Interpreter "${checker}" fences --root "${PROJECT_SOURCE_DIR}" ${docs})
set_tests_properties(docs.fences PROPERTIES TIMEOUT 60 LABELS docs)

# What the docs run and compile is independent of the sanitizers: a sanitizer build only repeats it
# (slower), so only plain builds run and compile the docs.
if(RMDP_SANITIZE)
  return()
endif()

# The checker itself, on small markdown files of its own.
add_test(NAME docs.checker
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_check_docs.py" "${checker}")
set_tests_properties(docs.checker PROPERTIES TIMEOUT 120 LABELS docs)

# The splicer of the generated blocks (scripts/splice_fragments.py), on small markdown files of its
# own, and docs/reproduction.md holds a marker for each block the claims program writes for the
# navigation and sensitivity studies (the fixture's blocks name them; their text is the fixture's).
add_test(NAME docs.splice
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_splice_fragments.py"
    "${PROJECT_SOURCE_DIR}/scripts/splice_fragments.py" "${PROJECT_SOURCE_DIR}/docs/reproduction.md"
    "${CMAKE_CURRENT_SOURCE_DIR}/data/reproduction_fragments.md")
set_tests_properties(docs.splice PROPERTIES TIMEOUT 120 LABELS docs)

# The generated tables and figures of the docs are what the code produces: the one documented
# command, scripts/reproduce_docs.sh, in --check mode with this build's programs: the paper-scale
# navigation study and the sensitivity study of its variants (about 5 minutes of
# CPU time together). It needs the examples (RMDP_BUILD_EXAMPLES).
if(TARGET rmdp_navigation_claims)
  add_test(NAME docs.reproduction
    COMMAND "${PROJECT_SOURCE_DIR}/scripts/reproduce_docs.sh" --check --build "${PROJECT_BINARY_DIR}" --jobs 2)
  set_tests_properties(docs.reproduction PROPERTIES TIMEOUT 1500 LABELS docs PROCESSORS 2)
endif()

# One test per markdown file with blocks to run; the commands of a file depend on each other.
execute_process(COMMAND "${Python3_EXECUTABLE}" "${checker}" runnable ${docs}
  OUTPUT_VARIABLE runnable OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "scripts/check_docs.py runnable failed")
endif()
string(REPLACE "\n" ";" runnable "${runnable}")
set(path_args --path "$<TARGET_FILE_DIR:rmdp>")
if(TARGET rmdp_navigation_claims)
  list(APPEND path_args --path "$<TARGET_FILE_DIR:rmdp_navigation_claims>")
endif()
foreach(file IN LISTS runnable)
  # docs.run.README for README.md, docs.run.cli for docs/cli.md, docs.run.schemas.README for
  # docs/schemas/README.md.
  file(RELATIVE_PATH name "${PROJECT_SOURCE_DIR}/docs" "${file}")
  string(REGEX REPLACE "^\\.\\./" "" name "${name}")
  string(REGEX REPLACE "\\.md$" "" name "${name}")
  string(REPLACE "/" "." name "${name}")
  add_test(NAME docs.run.${name}
    COMMAND Python3::Interpreter "${checker}" run "${file}" --source "${PROJECT_SOURCE_DIR}"
      --root "${PROJECT_SOURCE_DIR}" ${path_args} --timeout 120)
  set_tests_properties(docs.run.${name} PROPERTIES TIMEOUT 300 LABELS docs)
endforeach()

# The ```cpp blocks, written into the build folder at configure time and compiled by docs.cpp
# (not by the default build: a snippet that stops compiling fails a named test, it does not stop
# the build). Each is a complete translation unit against the public headers; docs/cli.md's may
# also use the CLI's private headers.
set(snippet_dir "${CMAKE_CURRENT_BINARY_DIR}/snippets")
execute_process(COMMAND "${Python3_EXECUTABLE}" "${checker}" cpp --out "${snippet_dir}"
  --root "${PROJECT_SOURCE_DIR}" ${docs}
  OUTPUT_VARIABLE snippets OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "scripts/check_docs.py cpp failed")
endif()
string(REPLACE "\n" ";" snippets "${snippets}")
set(cli_snippets ${snippets})
list(FILTER cli_snippets INCLUDE REGEX "/cli_l[0-9]+\\.cpp$")
list(FILTER snippets EXCLUDE REGEX "/cli_l[0-9]+\\.cpp$")
set(snippet_targets "")
if(snippets)
  add_library(rmdp_docs_snippets OBJECT EXCLUDE_FROM_ALL ${snippets})
  target_link_libraries(rmdp_docs_snippets PRIVATE rmdp::base rmdp::confinement rmdp::model
    rmdp::gridworld rmdp::dsl rmdp::kb rmdp::domain rmdp::abstraction rmdp::learn rmdp::eval
    rmdp::agents rmdp::transfer rmdp::navigation rmdp::experiment rmdp_warnings)
  list(APPEND snippet_targets rmdp_docs_snippets)
endif()
if(cli_snippets)
  add_library(rmdp_docs_cli_snippets OBJECT EXCLUDE_FROM_ALL ${cli_snippets})
  target_link_libraries(rmdp_docs_cli_snippets PRIVATE $<TARGET_PROPERTY:rmdp,LINK_LIBRARIES>)
  target_include_directories(rmdp_docs_cli_snippets PRIVATE "${PROJECT_SOURCE_DIR}/src/5_applications/cli")
  list(APPEND snippet_targets rmdp_docs_cli_snippets)
endif()
add_test(NAME docs.cpp
  COMMAND "${CMAKE_COMMAND}" "-DPYTHON=${Python3_EXECUTABLE}" "-DCHECKER=${checker}"
    "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DSNIPPET_DIR=${snippet_dir}" "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DCONFIG=$<CONFIG>" "-DTARGETS=${snippet_targets}" "-DDOCS=${docs}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_snippets.cmake")
set_tests_properties(docs.cpp PROPERTIES TIMEOUT 600 LABELS docs)
