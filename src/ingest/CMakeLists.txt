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
  DEPS rt_core Threads::Threads nlohmann_json::nlohmann_json yaml-cpp PkgConfig::PCAP)
# The simulator room (src/sim) provides the "simulated" source once merged;
# until then the branch builds alone and the factory reports it missing.
# src/ is configured room by room with sim after ingest, so the check is
# deferred to the end of the configure step.
function(rt_ingest_link_sim)
  if(TARGET rt_sim)
    target_link_libraries(rt_ingest PUBLIC rt_sim)
    target_compile_definitions(rt_ingest PRIVATE RT_HAVE_SIM=1)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL rt_ingest_link_sim)
