# The shore operations console (docs/console.md): a read-only DDS participant, the fleet view and its alerts,
# an HTTP + WebSocket server (Boost.Beast from libboost-dev: Debian's well-kept HTTP/WebSocket library,
# header-only over Boost.Asio, so nothing else to link) and the page, built from web/ with Vite (npm ci).
find_package(Boost 1.74 REQUIRED)
rivermap_library(console
  SOURCES fleet_view.cpp alert_monitor.cpp console_json.cpp access_token.cpp http_server.cpp tile_top_view.cpp
          console_reader.cpp console_service.cpp
  PUBLIC_DEPS rivermap::dds rivermap::map nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS Boost::headers PkgConfig::CAIRO)
# Asio's deprecated pieces stay off; Beast's own sources are compiled in (header-only, separate compilation off).
target_compile_definitions(rivermap_console PRIVATE BOOST_ASIO_NO_DEPRECATED)

# The page: npm ci when the lockfile changes, then the type check and Vite's build into <build>/console_web,
# where rivermap-console finds it. Needs Node.js and npm (deploy/lib/common.sh installs them when missing).
find_program(RIVERMAP_NPM npm)
if(NOT RIVERMAP_NPM)
  message(FATAL_ERROR "npm not found: the console's page is built with it (deploy/test and deploy/demo install it)")
endif()
set(_web "${CMAKE_CURRENT_SOURCE_DIR}/web")
set(_web_out "${PROJECT_BINARY_DIR}/console_web")
file(GLOB _web_sources CONFIGURE_DEPENDS "${_web}/src/*" "${_web}/index.html" "${_web}/vite.config.ts"
     "${_web}/tsconfig.json" "${_web}/package.json")
add_custom_command(OUTPUT "${_web}/node_modules/.package-lock.json"
  COMMAND "${RIVERMAP_NPM}" ci --no-audit --no-fund --loglevel=error
  DEPENDS "${_web}/package-lock.json" WORKING_DIRECTORY "${_web}"
  COMMENT "console page: npm ci")
add_custom_command(OUTPUT "${_web_out}/index.html"
  COMMAND "${RIVERMAP_NPM}" run --silent build -- --outDir "${_web_out}" --emptyOutDir --logLevel warn
  DEPENDS ${_web_sources} "${_web}/node_modules/.package-lock.json" WORKING_DIRECTORY "${_web}"
  COMMENT "console page: type check and Vite build")
add_custom_target(rivermap_console_web ALL DEPENDS "${_web_out}/index.html")
