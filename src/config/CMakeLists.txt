# The embedded default configuration: config/default.yaml compiled in.
set(RT_DEFAULT_CONFIG ${PROJECT_SOURCE_DIR}/config/default.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RT_DEFAULT_CONFIG})
file(READ ${RT_DEFAULT_CONFIG} RT_DEFAULT_CONFIG_TEXT)
configure_file(embedded_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp @ONLY)

rt_library(rt_config SOURCES config_loader.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp
           DEPS rt_core rt_traffic yaml-cpp)
