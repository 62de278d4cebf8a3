# Onboard client: sensor inputs (Velodyne, GNSS), odometry, GNSS/SLAM positioning, the pipeline that runs a
# pass through them, and the programs over them. The DDS link to the shore comes with the service issue.
add_subdirectory(sensors)
add_subdirectory(odometry)
add_subdirectory(positioning)
add_subdirectory(pipeline)
add_subdirectory(tools)
