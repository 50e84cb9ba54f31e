rt_library(rt_ingest SOURCES frame_source_factory.cpp DEPS rt_core Threads::Threads)
