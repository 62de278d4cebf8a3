# Onboard client: sensor inputs (Velodyne, GNSS), odometry, GNSS/SLAM positioning, the pipeline that runs a
# pass through them, the DDS link to the shore (link/), and the programs over them.
add_subdirectory(sensors)
add_subdirectory(odometry)
add_subdirectory(positioning)
add_subdirectory(pipeline)
add_subdirectory(link)
add_subdirectory(recording)
add_subdirectory(replay)
add_subdirectory(onboard)
add_subdirectory(tools)
