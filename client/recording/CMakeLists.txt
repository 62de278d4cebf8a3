# Recording in service: the live client writes what it receives (Velodyne datagrams as pcap, NMEA lines as a
# log), one stream per sensor, in rotating files that appear whole under their final names, within a disk
# budget over the folder. Any trip can then become a survey pass through rivermap-import (client/sensors).
rivermap_library(recording
  SOURCES recording_name.cpp folder_lock.cpp folder_budget.cpp nmea_file_writer.cpp stream_recorder.cpp
          lidar_stream.cpp nmea_stream.cpp recorder.cpp
  PUBLIC_DEPS rivermap::velodyne rivermap::io rivermap::core)
