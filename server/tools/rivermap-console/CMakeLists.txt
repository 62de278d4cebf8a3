rivermap_program(rivermap-console SOURCES main.cpp DEPS rivermap::console rivermap::systemd CLI11::CLI11)
if(TARGET rivermap_console_web)
  add_dependencies(rivermap-console rivermap_console_web)
endif()
