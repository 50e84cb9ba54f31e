cmake_minimum_required(VERSION 3.25)
project(roadside-tracker VERSION 0.1.0 DESCRIPTION "Roadside lidar tracking daemon" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(RT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
set(RT_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
option(RT_BUILD_TESTS "Build the tests" ON)
option(RT_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

# Keep to the baseline ISA: Debian's PCL crashes when mixed with AVX code.
if(CMAKE_CXX_FLAGS MATCHES "march=native|mavx")
  message(FATAL_ERROR "Do not build with -march=native or AVX flags (Debian's PCL breaks)")
endif()

# No floating-point contraction (fused multiply-add) on any ISA: GCC fuses
# a * b + c on arm64 by default and not on baseline x86-64, so unpinned the
# two builds round differently (tools/arm64 compares their outputs).
add_compile_options(-ffp-contract=off)

if(RT_SANITIZE)
  add_compile_options(-fsanitize=${RT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${RT_SANITIZE})
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
set_target_properties(GeographicLib::GeographicLib PROPERTIES
  IMPORTED_LOCATION ${GEOGRAPHICLIB_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${GEOGRAPHICLIB_INCLUDE_DIR})

# Every target of the project gets the same warnings.
function(rt_warnings target)
  # C++ only: the C code that idlc generates is compiled with its own defaults.
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion
                              -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>)
  if(RT_WERROR)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
endfunction()

# rt_library(NAME SOURCES ... [DEPS ...]): one static library per room of src/.
function(rt_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  rt_warnings(${name})
endfunction()

add_subdirectory(idl)
add_subdirectory(src)
add_subdirectory(tools)
# Packaging (CPack .deb) and install rules live beside the tools.
include(${PROJECT_SOURCE_DIR}/tools/packaging/packaging.cmake)

if(RT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
