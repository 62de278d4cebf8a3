# Replay: a pass folder's recorded sensor streams played as live ones (the other half of "the simulator speaks
# the wire"): Velodyne packets as UDP datagrams, NMEA lines into a pty or over UDP, paced in real time on the
# monotonic clock, with optional faults (drops, reordering, silences, sensor clock jumps) for the tests of a
# live client.
rivermap_library(replay
  SOURCES capture_stream.cpp nmea_line_stamps.cpp nmea_stream.cpp reordering_stream.cpp fault_settings.cpp
          fault_filter.cpp pacer.cpp stream_player.cpp udp_sink.cpp pty_sink.cpp replay_options.cpp
          replay_sources.cpp replay_session.cpp replay_report.cpp looped_stream.cpp nmea_time_shift.cpp packet_stamp.cpp
  PUBLIC_DEPS rivermap::core rivermap::velodyne rivermap::nmea
  PRIVATE_DEPS rivermap::dataset)
