# cmake -P script run by the package.metadata test (see CMakeLists.txt beside it): the release
# documents agree with each other and with the project.
#   - CHANGELOG.md has a section "## [X]" for the project's version and for CITATION.cff's
#     `version`, and CITATION.cff does not cite a version older than the project's;
#   - CITATION.cff's `license` is the license LICENSE holds.
cmake_minimum_required(VERSION 3.25)

foreach(var SOURCE_DIR PROJECT_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check_metadata.cmake: ${var} is not set")
  endif()
endforeach()

file(READ "${SOURCE_DIR}/CITATION.cff" citation)
file(READ "${SOURCE_DIR}/CHANGELOG.md" changelog)
file(READ "${SOURCE_DIR}/LICENSE" license_text)

if(NOT citation MATCHES "\nversion: \"?([0-9]+\\.[0-9]+\\.[0-9]+)\"?\n")
  message(FATAL_ERROR "CITATION.cff has no top-level `version: X.Y.Z`")
endif()
set(cited "${CMAKE_MATCH_1}")
foreach(version IN ITEMS "${PROJECT_VERSION}" "${cited}")
  string(REPLACE "." "\\." version_regex "${version}")
  if(NOT changelog MATCHES "\n## \\[${version_regex}\\]")
    message(FATAL_ERROR "CHANGELOG.md has no section '## [${version}]'")
  endif()
endforeach()
if(cited VERSION_LESS PROJECT_VERSION)
  message(FATAL_ERROR "CITATION.cff cites version ${cited}, older than the project's ${PROJECT_VERSION}")
endif()

if(NOT citation MATCHES "\nlicense: ([A-Za-z0-9.-]+)\n")
  message(FATAL_ERROR "CITATION.cff has no top-level `license: SPDX-ID`")
endif()
set(license_id "${CMAKE_MATCH_1}")
set(first_lines MIT "^MIT License\n" Apache-2.0 "^[ \t]*Apache License\n")
list(FIND first_lines "${license_id}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "CITATION.cff's license ${license_id} is not one this check knows")
endif()
math(EXPR at "${at} + 1")
list(GET first_lines ${at} license_regex)
if(NOT license_text MATCHES "${license_regex}")
  message(FATAL_ERROR "CITATION.cff says ${license_id}, LICENSE does not start as that license does")
endif()
message(STATUS "release documents agree: version ${cited}, license ${license_id}")
