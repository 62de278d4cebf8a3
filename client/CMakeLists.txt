# Onboard client: sensor inputs (Velodyne, GNSS), odometry and GNSS/SLAM positioning, tools over them.
# The DDS link to the shore comes with the service issue.
foreach(part sensors odometry positioning pipeline tools)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
