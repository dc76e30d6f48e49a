# Fuzz targets (docs/security.md). Each target source defines LLVMFuzzerTestOneInput and is built
# two ways:
#  - with RMDP_BUILD_TESTS: rmdp_fuzz_<name>_replay, the target with replay_main.cpp (no libFuzzer),
#    and the CTest test fuzz.replay_<name>, which feeds it every input of
#    tests/fuzz-regressions/<name>/ (each input that ever crashed a fuzzer) and the seed files
#    (replay_main.cpp: a crash or an uncaught exception fails the test);
#  - with RMDP_BUILD_FUZZERS (clang only): rmdp_fuzz_<name>, the libFuzzer program run by
#    scripts/fuzz.sh. The project's libraries are then instrumented for coverage (rmdp_sanitizers).

set(RMDP_FUZZ_REGRESSIONS "${PROJECT_SOURCE_DIR}/tests/fuzz-regressions")

# rmdp_fuzz_target(<name> SOURCE <file> DEPENDS <targets...> SEEDS <files or folders...>)
function(rmdp_fuzz_target name)
  cmake_parse_arguments(ARG "" "SOURCE" "DEPENDS;SEEDS" ${ARGN})
  if(RMDP_BUILD_TESTS)
    add_executable(rmdp_fuzz_${name}_replay ${ARG_SOURCE} replay_main.cpp)
    target_link_libraries(rmdp_fuzz_${name}_replay PRIVATE ${ARG_DEPENDS} rmdp_warnings rmdp_sanitizers)
    add_test(NAME fuzz.replay_${name}
      COMMAND rmdp_fuzz_${name}_replay "${RMDP_FUZZ_REGRESSIONS}/${name}" ${ARG_SEEDS})
    set_tests_properties(fuzz.replay_${name} PROPERTIES TIMEOUT 120 LABELS fuzz
      PASS_REGULAR_EXPRESSION "replay: [0-9]+ input\\(s\\), no crash")
  endif()
  if(RMDP_BUILD_FUZZERS)
    add_executable(rmdp_fuzz_${name} ${ARG_SOURCE})
    target_link_libraries(rmdp_fuzz_${name} PRIVATE ${ARG_DEPENDS} rmdp_sanitizers)
    target_link_options(rmdp_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

file(GLOB _rmdp_fuzz_dsl_seeds "${PROJECT_SOURCE_DIR}/domains/*.rmdp" "${PROJECT_SOURCE_DIR}/tests/5_applications/cli/data/*.rmdp"
  "${PROJECT_SOURCE_DIR}/fuzz/seeds/dsl/*.rmdp")
file(GLOB _rmdp_fuzz_kb_seeds "${PROJECT_SOURCE_DIR}/kb/*.pl")

rmdp_fuzz_target(dsl SOURCE fuzz_dsl.cpp DEPENDS rmdp::dsl rmdp::domain SEEDS ${_rmdp_fuzz_dsl_seeds})
file(GLOB _rmdp_fuzz_ppddl_seeds "${PROJECT_SOURCE_DIR}/domains/ppddl/*.pddl" "${PROJECT_SOURCE_DIR}/tests/2_front_end/ppddl/diagnostics/*.input")
rmdp_fuzz_target(ppddl SOURCE fuzz_ppddl.cpp DEPENDS rmdp::ppddl rmdp::domain SEEDS ${_rmdp_fuzz_ppddl_seeds})
rmdp_fuzz_target(kb SOURCE fuzz_kb.cpp DEPENDS rmdp::kb SEEDS ${_rmdp_fuzz_kb_seeds})

# Findings that need state built up over many runs of one engine (the fuzzer found them after
# thousands of inputs): each input of tests/fuzz-regressions/kb-accumulating/ is run 20,000 times.
# Not in the sanitizer build: what it pins is libswipl's own abort, which needs no sanitizer to
# show, and 40,000 engine runs under ASan would take a large share of the test budget.
if(RMDP_BUILD_TESTS AND NOT RMDP_SANITIZE)
  add_test(NAME fuzz.replay_kb_accumulating
    COMMAND rmdp_fuzz_kb_replay -repeat=20000 "${RMDP_FUZZ_REGRESSIONS}/kb-accumulating")
  set_tests_properties(fuzz.replay_kb_accumulating PROPERTIES TIMEOUT 600 LABELS fuzz
    PASS_REGULAR_EXPRESSION "replay: [0-9]+ input\\(s\\), no crash")
endif()
