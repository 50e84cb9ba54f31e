rt_library(rt_pipeline SOURCES pipeline.cpp process_usage.cpp
           DEPS rt_core rt_ingest rt_calibrate rt_preprocess rt_track rt_traffic rt_geo spdlog::spdlog Threads::Threads)
