# Velodyne sensors in every form they reach us: the model tables (lasers, firing timing), the packet layout
# (decoding and encoding), calibrations (the ROS velodyne YAML), the sensor clock, pcap captures (libpcap) and
# their decoding into sweeps. Shared: the boat reads live packets with it (client/sensors), pass folders hold
# captures (shared/dataset), and the simulator writes them (shared/sim).
rivermap_library(velodyne
  SOURCES velodyne_model.cpp velodyne_calibration.cpp velodyne_packet.cpp velodyne_decoder.cpp pcap_reader.cpp
          velodyne_pcap_source.cpp velodyne_clock.cpp velodyne_capture.cpp pcap_writer.cpp capture_sweep_reader.cpp
  PUBLIC_DEPS rivermap::io rivermap::nmea
  PRIVATE_DEPS PkgConfig::PCAP yaml-cpp)
