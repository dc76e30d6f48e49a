# The data rmdp ships (domains, knowledge bases, the examples' experiment files and scripts) and
# its documents: where they are installed, and how the programs find them.
#
# <prefix>/share/rmdp/{domains,kb,examples/<name>} keep the source tree's relative layout, so that
# a domain's `kb include "../kb/x.pl"` and an experiment file's `file = "../../domains/x.rmdp"`
# resolve there as they do in the source tree. The programs find that folder relative to their
# own executable (RMDP_DATA_FROM_BIN), so an installed prefix can be moved as a whole. In the build
# tree the same relative path leads to links to the source tree's folders, so that the built rmdp
# accepts the same short names as the installed one.

set(RMDP_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/rmdp")
file(RELATIVE_PATH RMDP_DATA_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}"
  "${CMAKE_INSTALL_FULL_DATADIR}/rmdp")

# The build tree's programs are in ${PROJECT_BINARY_DIR}/bin (src/5_applications/cli).
cmake_path(ABSOLUTE_PATH RMDP_DATA_FROM_BIN BASE_DIRECTORY "${PROJECT_BINARY_DIR}/bin"
  NORMALIZE OUTPUT_VARIABLE _rmdp_build_data)
cmake_path(IS_PREFIX PROJECT_BINARY_DIR "${_rmdp_build_data}" NORMALIZE _rmdp_build_data_inside)
if(_rmdp_build_data_inside)
  file(MAKE_DIRECTORY "${_rmdp_build_data}")
  foreach(folder domains kb examples)
    set(link "${_rmdp_build_data}/${folder}")
    if(IS_SYMLINK "${link}")
      file(READ_SYMLINK "${link}" target)
      if(NOT target STREQUAL "${PROJECT_SOURCE_DIR}/${folder}")  # the source tree was moved
        file(REMOVE "${link}")
      endif()
    endif()
    if(NOT EXISTS "${link}" AND NOT IS_SYMLINK "${link}")
      file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${folder}" "${link}" SYMBOLIC)
    endif()
  endforeach()
endif()

# rmdp_install_data(): the install rules of the data and the documents.
function(rmdp_install_data)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/domains/" DESTINATION "${RMDP_DATA_INSTALL_DIR}/domains"
    FILES_MATCHING PATTERN "*.rmdp" PATTERN "*.map" PATTERN "*.facts" PATTERN "*.pddl")
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/kb/" DESTINATION "${RMDP_DATA_INSTALL_DIR}/kb" FILES_MATCHING PATTERN "*.pl")
  # What rmdp run, rmdp report and rmdp_navigation_claims read: the experiment file and the
  # figures' gnuplot scripts (not the example programs' sources).
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/examples/navigation/" DESTINATION "${RMDP_DATA_INSTALL_DIR}/examples/navigation"
    FILES_MATCHING PATTERN "*.toml" PATTERN "*.gp")
  install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/LICENSE"
    "${PROJECT_SOURCE_DIR}/CITATION.cff" "${PROJECT_SOURCE_DIR}/CHANGELOG.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
  # Below docs/, as in the source tree, so that README.md's links to docs/*.md keep working.
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}/docs")
endfunction()
