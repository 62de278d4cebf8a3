# Live sensor inputs: Velodyne packets from UDP (decoded by shared/velodyne); GNSS from NMEA devices and logs,
# and from gpsd (libgps); the import of recordings into dataset folders. PCL stays out of here: it is a test
# reference only.
rivermap_library(sensors
  SOURCES velodyne_udp_source.cpp gpsd_client.cpp serial_port.cpp nmea_device.cpp recording_import.cpp
  PUBLIC_DEPS rivermap::io rivermap::nmea rivermap::geo rivermap::dataset rivermap::velodyne
  PRIVATE_DEPS PkgConfig::GPS)
