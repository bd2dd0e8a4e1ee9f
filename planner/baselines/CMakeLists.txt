# dsgx::baselines — the comparison's baseline planners (issue 7): voxel frontiers (FUEL-like),
# mesh frontiers (the thesis's cost-utility agent) and the random floor. Each is a
# planner::Planner sharing the DSG planner's navigation. Keep the source list alphabetical.
add_library(dsgx_baselines
  src/baseline_navigation.cc
  src/frontier_viewpoints.cc
  src/mesh_frontier.cc
  src/mesh_frontier_planner.cc
  src/random_planner.cc
  src/voxel_frontier_planner.cc
)
add_library(dsgx::baselines ALIAS dsgx_baselines)
target_include_directories(dsgx_baselines PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_baselines PUBLIC dsgx::planner dsgx::places dsgx::core Eigen3::Eigen
                                     PRIVATE dsgx::render fmt::fmt)
dsgx_target_warnings(dsgx_baselines)
