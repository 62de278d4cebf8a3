# One place that sets the language standard, the warnings and the include root of every rivermap target.
# Includes are spelled from the repository root ("shared/nmea/nmea_parser.hpp"), so a path names its folder.
function(rivermap_target_defaults target)
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_features(${target} INTERFACE cxx_std_17)
    target_include_directories(${target} INTERFACE "${PROJECT_SOURCE_DIR}")
    return()
  endif()
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion
                              -Wno-sign-conversion>)
endfunction()

# A static library of one folder, with its namespaced alias (rivermap::<name>).
function(rivermap_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(rivermap_${name} STATIC ${ARG_SOURCES})
  add_library(rivermap::${name} ALIAS rivermap_${name})
  rivermap_target_defaults(rivermap_${name})
  target_link_libraries(rivermap_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# A program: thin main.cpp over the libraries.
function(rivermap_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  rivermap_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endfunction()
