# libFuzzer targets for every decoder and for the pcap path (cmake --preset fuzz).
# The ingest sources are compiled again here with coverage instrumentation and
# ASan/UBSan, so the regular rt_ingest library stays uninstrumented.
if(NOT RT_BUILD_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RT_BUILD_FUZZ needs clang (cmake --preset fuzz)")
endif()

get_target_property(_ingest_sources rt_ingest SOURCES)
set(_fuzz_sources "")
foreach(s ${_ingest_sources})
  list(APPEND _fuzz_sources ${PROJECT_SOURCE_DIR}/src/ingest/${s})
endforeach()
set(_fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(rt_ingest_fuzz STATIC ${_fuzz_sources})
target_include_directories(rt_ingest_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rt_ingest_fuzz PUBLIC rt_core Threads::Threads nlohmann_json::nlohmann_json yaml-cpp PkgConfig::PCAP)
target_compile_options(rt_ingest_fuzz PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_flags})
target_link_options(rt_ingest_fuzz PUBLIC ${_fuzz_flags})
rt_warnings(rt_ingest_fuzz)

foreach(target fuzz_ouster fuzz_velodyne fuzz_hesai fuzz_pcap fuzz_metadata)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rt_ingest_fuzz)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${_fuzz_flags})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  rt_warnings(${target})
endforeach()

# The configuration parser (issue: reliability). Instrumented copy of the config room.
add_library(rt_config_fuzz STATIC ${PROJECT_SOURCE_DIR}/src/config/config_loader.cpp
                                  ${PROJECT_SOURCE_DIR}/src/traffic/traffic_config.cpp
                                  ${PROJECT_BINARY_DIR}/src/config/embedded_config.cpp)
target_include_directories(rt_config_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rt_config_fuzz PUBLIC rt_core yaml-cpp)
target_compile_options(rt_config_fuzz PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_flags})
target_link_options(rt_config_fuzz PUBLIC ${_fuzz_flags})
rt_warnings(rt_config_fuzz)
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE rt_config_fuzz)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer ${_fuzz_flags})
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
rt_warnings(fuzz_config)
