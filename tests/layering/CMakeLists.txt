# The layering as a test (docs/architecture.md, "Layers"). rmdp_add_library already refuses, at
# configure time, a dependency on a higher layer or an undeclared peer; these tests add the include
# check over the sources and show that both checks catch a violation.

set(RMDP_LAYER_SCANNER "${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake")

# Every #include "rmdp/..." of include/ and src/, against the layer table of this configure step.
add_test(NAME layering.includes
  COMMAND "${CMAKE_COMMAND}" "-DLAYER_TABLE=${PROJECT_BINARY_DIR}/rmdp-layers.txt"
          "-DROOT=${PROJECT_SOURCE_DIR}" -P "${RMDP_LAYER_SCANNER}")
set_tests_properties(layering.includes PROPERTIES TIMEOUT 120 LABELS layering)

# The include check on a well-layered fixture tree (fixtures/tree), as it is and with one
# violation added: layering.scanner.<case> appends <text> to <file>, expects <exit code> and a
# report containing <expected>.
function(rmdp_add_scanner_test case file text result expected)
  add_test(NAME layering.scanner.${case}
    COMMAND "${CMAKE_COMMAND}" "-DSCANNER=${RMDP_LAYER_SCANNER}"
            "-DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/tree"
            "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/scanner-${case}"
            "-DMUTATE_FILE=${file}" "-DMUTATE_TEXT=${text}"
            "-DEXPECT_RESULT=${result}" "-DEXPECT=${expected}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/run_scanner_fixture.cmake")
  set_tests_properties(layering.scanner.${case} PROPERTIES TIMEOUT 60 LABELS layering)
endfunction()
rmdp_add_scanner_test(clean "" "" 0 "layering holds: 7 files of 6 modules")
rmdp_add_scanner_test(upward include/rmdp/1_model/model/task.hpp
  "#include <rmdp/2_front_end/domain/compiler.hpp>" 1
  "include/rmdp/1_model/model/task.hpp:4: model (layer model) includes rmdp/2_front_end/domain/compiler.hpp of the higher layer front_end")
rmdp_add_scanner_test(peer src/2_front_end/domain/compiler.cpp
  "#include <rmdp/2_front_end/kb/engine.hpp>" 1
  "src/2_front_end/domain/compiler.cpp:5: domain includes rmdp/2_front_end/kb/engine.hpp of kb, a module of its own layer front_end that it does not declare in PEERS")
rmdp_add_scanner_test(folder src/2_front_end/domain/compiler.cpp
  "#include <rmdp/1_model/dsl/ast.hpp>" 1
  "src/2_front_end/domain/compiler.cpp:5: rmdp/1_model/dsl/ast.hpp puts module dsl in 1_model/, but its layer front_end has the folder 2_front_end/")
rmdp_add_scanner_test(unknown include/rmdp/2_front_end/dsl/ast.hpp
  "#include <rmdp/2_front_end/lexer/token.hpp>" 1
  "include/rmdp/2_front_end/dsl/ast.hpp:4: rmdp/2_front_end/lexer/token.hpp names 'lexer', which is not a declared module")
rmdp_add_scanner_test(placement src/1_model/dsl/lexer.cpp "// in the model's folder" 1
  "src/1_model/dsl/lexer.cpp: module dsl is in layer front_end, so its files belong in 2_front_end/, not 1_model/")
rmdp_add_scanner_test(test_placement tests/2_front_end/model/test_task.cpp "// a model test" 1
  "tests/2_front_end/model/test_task.cpp: module model is in layer model, so its files belong in 1_model/, not 2_front_end/")

# The configure-time rule of rmdp_add_library on a tiny project (configure_fixture): well layered
# it configures and writes the layer table the include check reads; a dependency on a higher layer
# or on an undeclared peer stops the configure step.
function(rmdp_add_configure_test case result expected)
  add_test(NAME layering.configure.${case}
    COMMAND "${CMAKE_COMMAND}" "-DRMDP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
            "-DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/configure_fixture"
            "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/configure-${case}" "-DCASE=${case}"
            "-DGENERATOR=${CMAKE_GENERATOR}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
            "-DEXPECT_RESULT=${result}" "-DEXPECT=${expected}" ${ARGN}
            -P "${CMAKE_CURRENT_SOURCE_DIR}/run_configure_fixture.cmake")
  set_tests_properties(layering.configure.${case} PROPERTIES TIMEOUT 120 LABELS layering)
endfunction()
rmdp_add_configure_test(ok 0 "the layering of the fixture holds"
  "-DEXPECT_TABLE=base:base:0:,model:model:1:,dsl:front_end:2:,kb:front_end:2:,domain:front_end:2:dsl,tool:front_end:2:*")
rmdp_add_configure_test(upward 1
  "rmdp_add_library(shortcut): layer 'model' may not depend on rmdp::dsl of the higher layer 'front_end'")
rmdp_add_configure_test(undeclared 1
  "rmdp_add_library(lookahead): rmdp::learn is not declared yet: a module may use only the modules of lower layers and its peers, declared before it")
rmdp_add_configure_test(peer 1
  "rmdp_add_library(checker): rmdp::kb is in the same layer 'front_end'; name it in PEERS to allow that")

# The tree listing docs/architecture.md shows is the tree's.
add_test(NAME layering.doc_listing
  COMMAND "${CMAKE_COMMAND}" "-DROOT=${PROJECT_SOURCE_DIR}" "-DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/check_tree_listing.cmake")
set_tests_properties(layering.doc_listing PROPERTIES TIMEOUT 60 LABELS layering)
