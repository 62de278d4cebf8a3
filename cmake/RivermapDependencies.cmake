# Every third-party package is found here, once. Debian 12 packages only (deploy/packages.txt lists them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CycloneDDS 0.10 REQUIRED)            # also brings idlc_generate()
find_package(octomap 1.9 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)          # scenario, manifest and report files (JSON)
find_package(CLI11 2.1 REQUIRED)                   # command lines of every program
find_package(GTest 1.12 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)   # PNG plots of the evaluation tool
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)  # Velodyne captures (pcap files); before PCL, whose pcap support needs it
pkg_check_modules(GPS REQUIRED IMPORTED_TARGET libgps)    # live GNSS through gpsd's own client library
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)  # sd_notify: readiness and the watchdog under systemd
find_package(yaml-cpp 0.7 REQUIRED)                       # Velodyne calibrations in the ROS velodyne_pointcloud YAML
find_package(OpenSSL 3.0 REQUIRED COMPONENTS Crypto)      # SHA-256 of map tiles, certificate checks (libcrypto only)

# Cyclone's DDS Security plugins: Debian keeps them out of the linker path (libddsc0debian/), so participants
# name them by full path (shared/dds/security_identity.cpp).
find_path(RIVERMAP_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/x86_64-linux-gnu/libddsc0debian
  NO_DEFAULT_PATH DOC "folder of Cyclone DDS's security plugins (libdds_security_auth.so ...)")
if(NOT RIVERMAP_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) not found: install libddsc0debian")
endif()

# PCL: only the components we use. Its config is slow and drags VTK flags; keep it to these.
find_package(PCL 1.13 REQUIRED COMPONENTS common io registration search kdtree)  # registration: baselines in benchmarks

# Debian ships only FindGeographicLib.cmake (no config package): make the imported target once.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib 2.1 REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()

# OctoMap's config exports plain variables; wrap them in a target too.
if(NOT TARGET rivermap_octomap)
  add_library(rivermap_octomap INTERFACE)
  target_include_directories(rivermap_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(rivermap_octomap INTERFACE ${OCTOMAP_LIBRARIES})
  add_library(rivermap::octomap ALIAS rivermap_octomap)
endif()

# PCL likewise, as one interface target, so only the targets that need PCL see its headers.
if(NOT TARGET rivermap_pcl)
  add_library(rivermap_pcl INTERFACE)
  target_include_directories(rivermap_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(rivermap_pcl INTERFACE ${PCL_LIBRARIES})
  target_compile_definitions(rivermap_pcl INTERFACE ${PCL_DEFINITIONS})
  add_library(rivermap::pcl ALIAS rivermap_pcl)
endif()
