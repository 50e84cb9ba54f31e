rt_library(rt_daemon SOURCES logging.cpp output_sink.cpp systemd_notifier.cpp
           DEPS rt_pipeline rt_dds rt_record rt_config spdlog::spdlog PkgConfig::SYSTEMD)

add_executable(roadside-tracker main.cpp)
target_link_libraries(roadside-tracker PRIVATE rt_app rt_daemon rt_ingest rt_calibrate_source)
rt_warnings(roadside-tracker)
