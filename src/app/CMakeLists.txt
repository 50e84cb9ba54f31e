# What every program's main() shares: the common command-line options (CLI11),
# loading the configuration with a message that names the program, and the
# signals taken synchronously (SIGINT/SIGTERM stop, SIGHUP reloads, ...).
rt_library(rt_app SOURCES cli.cpp signals.cpp DEPS rt_config CLI11::CLI11)
target_compile_definitions(rt_app PRIVATE RT_VERSION="${PROJECT_VERSION}")
