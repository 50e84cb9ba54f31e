find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(rt_test_main STATIC test_main.cpp)
target_link_libraries(rt_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(rt_test_main PUBLIC
  RT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RT_BINARY_DIR="${PROJECT_BINARY_DIR}")

# rt_test(NAME SOURCES ... LIBS ... [LABELS label]): one Catch2 binary, each
# TEST_CASE registered with CTest so the runner's summary shows them.
# One label per binary: unit, pipeline (also run under TSan), e2e (separate
# processes over DDS), package. A TEST_CASE tagged [data] reads $RT_DATA_DIR
# (by default ../shared/data):
# it also carries the `data` label, and exits kSkipReturnCode (77) when the
# data is absent, which CTest reports as "Skipped" (RT_REQUIRE_DATA=1 makes
# that a failure instead; RT_REQUIRE_DATA refuses to run in an untagged test).
# Under an emulator (the arm64 build under qemu-user, tools/arm64) a test runs
# 5-30 times slower: a longer timeout.
set(RT_TEST_TIMEOUT 300)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(RT_TEST_TIMEOUT 3000)
endif()

function(rt_test name)
  cmake_parse_arguments(ARG "" "LABELS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rt_test_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  rt_warnings(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # A test name is a CMake list element: a ';' in a TEST_CASE name splits it
  # into names that match no test case. Warnings NoTests (such a run fails
  # instead of passing with nothing run) and NoAssertions (a test case that
  # checked nothing fails) are set by test_main.cpp for every run: Catch2 2
  # takes a single --warn, and the one on the CTest command line shows it.
  # Which kinds of TEST_CASE the sources hold: its name and tags, two
  # string literals (on one line or two), the tags with [data] or not; a
  # source edit re-reads them.
  set(n_all 0)
  set(n_data 0)
  foreach(src ${ARG_SOURCES})
    file(READ ${src} text)
    string(REGEX MATCHALL "\nTEST_CASE\\(\"[^\"]*\"[ \t\r\n]*,[ \t\r\n]*\"[^\"]*\"" cases "\n${text}")
    foreach(c IN LISTS cases)
      math(EXPR n_all "${n_all} + 1")
      if(c MATCHES "\\[data\\]")
        math(EXPR n_data "${n_data} + 1")
      endif()
    endforeach()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
  endforeach()
  if(n_all GREATER n_data)
    catch_discover_tests(${name} TEST_SPEC "~[data]" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         EXTRA_ARGS --warn NoAssertions
                         PROPERTIES LABELS ${ARG_LABELS} TIMEOUT ${RT_TEST_TIMEOUT})
  endif()
  if(n_data GREATER 0)
    # A list cannot pass through catch_discover_tests' PROPERTIES: the second
    # label and the skip code are set by a CTest include file read after the
    # one that adds the tests (it sets ${name}_DATA_TESTS).
    catch_discover_tests(${name} TEST_SPEC "[data]" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         EXTRA_ARGS --warn NoAssertions
                         TEST_LIST ${name}_DATA_TESTS
                         PROPERTIES TIMEOUT ${RT_TEST_TIMEOUT})
    set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_data_labels.cmake)
    file(WRITE ${labels_file}
         "if(${name}_DATA_TESTS)\n"
         "  set_tests_properties(\${${name}_DATA_TESTS} PROPERTIES LABELS \"${ARG_LABELS};data\" SKIP_RETURN_CODE 77)\n"
         "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  endif()
endfunction()

foreach(room core calibrate preprocess detect track traffic geo ingest sim eval config dds idl pipeline app daemon faults ops accuracy bench)
  add_subdirectory(${room})
endforeach()
