# Sensor ingest: packet sources (live UDP, pcap replay, PCD folders), decoders
# per sensor family, frame assembly, and the FrameSource factory.
rt_library(rt_ingest
  SOURCES
    ouster_metadata.cpp
    ouster_decoder.cpp
    velodyne_decoder.cpp
    hesai_decoder.cpp
    pcap_stream.cpp
    udp_stream.cpp
    decoding_frame_source.cpp
    pcd_io.cpp
    pcd_source.cpp
    decoder_factory.cpp
    frame_source_factory.cpp
    capture_export.cpp
    sensor_view.cpp
  DEPS rt_core rt_sim Threads::Threads nlohmann_json::nlohmann_json yaml-cpp PkgConfig::PCAP)
