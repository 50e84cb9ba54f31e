rt_library(rt_record SOURCES jsonl.cpp jsonl_writer.cpp DEPS rt_core rt_traffic Threads::Threads)
