# The service's DDS layer over Cyclone DDS's C API: profiles from deploy/dds, one topic/QoS table, a
# participant that creates writers and readers from it, message conversions and the scan encoding.
rivermap_library(dds
  SOURCES dds_profile.cpp service_topics.cpp participant.cpp security_identity.cpp message_conversions.cpp scan_codec.cpp
  PUBLIC_DEPS rivermap::idl rivermap::core Eigen3::Eigen
  PRIVATE_DEPS rivermap::io OpenSSL::Crypto)
target_compile_definitions(rivermap_dds PRIVATE RIVERMAP_DDS_SECURITY_PLUGIN_DIR="${RIVERMAP_DDS_SECURITY_PLUGIN_DIR}")
