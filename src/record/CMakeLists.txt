rt_library(rt_record SOURCES jsonl.cpp DEPS rt_core rt_traffic)
