# Real sensor inputs: Velodyne packets (pcap files through libpcap, live UDP) decoded into sweeps with the
# ROS velodyne calibration (yaml-cpp); GNSS from NMEA devices and logs, and from gpsd (libgps); the import of
# recordings into dataset folders. PCL stays out of here: it is a test reference only.
rivermap_library(sensors
  SOURCES velodyne_model.cpp velodyne_calibration.cpp velodyne_packet.cpp velodyne_decoder.cpp
          pcap_reader.cpp velodyne_source.cpp velodyne_clock.cpp velodyne_capture.cpp gpsd_client.cpp nmea_device.cpp
          recording_import.cpp
  PUBLIC_DEPS rivermap::io rivermap::nmea rivermap::geo rivermap::dataset
  PRIVATE_DEPS PkgConfig::PCAP PkgConfig::GPS yaml-cpp)
