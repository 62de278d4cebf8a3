# Replaces folder TO with a copy of folder FROM (a test's own copy of a fixture it changes).
# Usage: cmake -DFROM=dir -DTO=dir -P fresh_copy.cmake
if(NOT IS_DIRECTORY "${FROM}")
  message(FATAL_ERROR "fresh_copy: ${FROM} is not a folder")
endif()
file(REMOVE_RECURSE "${TO}")
file(COPY "${FROM}/" DESTINATION "${TO}")
