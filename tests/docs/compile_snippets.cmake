# docs.cpp: the extracted ```cpp blocks are those of the markdown files as they are now, and they
# compile. Compiler messages name the markdown file and line (the snippets start with #line).
execute_process(COMMAND "${PYTHON}" "${CHECKER}" cpp --check "${SNIPPET_DIR}" --root "${SOURCE_DIR}" ${DOCS}
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the extracted C++ snippets do not match the docs")
endif()
foreach(target IN LISTS TARGETS)
  set(config_args "")
  if(CONFIG)
    set(config_args --config "${CONFIG}")
  endif()
  execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BUILD_DIR}" --target "${target}" ${config_args}
    RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "a C++ snippet of the docs does not compile (target ${target})")
  endif()
endforeach()
