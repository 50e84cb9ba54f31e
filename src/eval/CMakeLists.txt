# The evaluator: tracking metrics over plain structs (metrics.cpp), the JSON
# lines / report edges (report.cpp) and the cairo pictures (plots.cpp).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
rt_library(rt_eval SOURCES metrics.cpp report.cpp plots.cpp recording_page.cpp traffic_eval.cpp
  DEPS rt_core rt_traffic nlohmann_json::nlohmann_json PkgConfig::CAIRO)
