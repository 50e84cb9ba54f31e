rt_test(test_sim SOURCES test_ray_geometry.cpp test_trajectory.cpp test_scenario_files.cpp test_packets.cpp test_stream.cpp
  test_real_layout.cpp test_sensor_presets.cpp test_spin_presets.cpp
  LIBS rt_sim rt_ingest PkgConfig::PCAP nlohmann_json::nlohmann_json LABELS unit)
