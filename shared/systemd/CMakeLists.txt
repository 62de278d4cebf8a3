# Telling systemd how a service is (sd_notify from Debian's libsystemd): the server and the onboard client.
rivermap_library(systemd SOURCES notifier.cpp PRIVATE_DEPS PkgConfig::SYSTEMD)
