# NMEA 0183: checksums and framing, sentence decoding, receiver byte streams (binary frames skipped),
# epoch-grouping log reader, sentence writer.
rivermap_library(nmea
  SOURCES gnss_fix.cpp nmea_sentence.cpp nmea_decode.cpp receiver_stream_splitter.cpp nmea_log.cpp nmea_writer.cpp
  PUBLIC_DEPS rivermap::core rivermap::io)
