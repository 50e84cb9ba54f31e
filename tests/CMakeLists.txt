find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(rt_test_main STATIC test_main.cpp)
target_link_libraries(rt_test_main PUBLIC Catch2::Catch2)
target_compile_definitions(rt_test_main PUBLIC
  RT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RT_BINARY_DIR="${PROJECT_BINARY_DIR}")

# rt_test(NAME SOURCES ... LIBS ... [LABELS label]): one Catch2 binary, each
# TEST_CASE registered with CTest so the runner's summary shows them.
# One label per binary: unit, pipeline (also run under TSan), data (reads
# ../shared/data), e2e (separate processes over DDS), package.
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
  # into names that match no test case. --warn NoTests makes such a run fail
  # instead of passing with nothing run.
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS ${ARG_LABELS} TIMEOUT 300)
endfunction()

foreach(room core calibrate preprocess detect track traffic geo ingest sim eval config dds idl pipeline daemon faults ops accuracy bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()
