rt_library(rt_dds SOURCES dds_publisher.cpp dds_subscriber.cpp dds_domain.cpp serdata_pool.cpp
           DEPS rt_core rt_traffic rt_idl CycloneDDS::ddsc spdlog::spdlog)
