# Plain value types shared by every module (poses, trajectories, section kinds, the input error).
add_library(rivermap_core INTERFACE)
add_library(rivermap::core ALIAS rivermap_core)
rivermap_target_defaults(rivermap_core)
target_link_libraries(rivermap_core INTERFACE Eigen3::Eigen)
