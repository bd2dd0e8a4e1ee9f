# dsgx::planner — exploration: the Planner interface, the weighted-entropy utility of the scene
# graph, viewpoints, TSP ordering and navigation paths. Keep each source list alphabetical.
set(DSGX_PLANNER_CORE_SOURCES
  src/backtrack.cc
  src/dsg_planner.cc
  src/dsg_planner_frontier.cc
  src/exploration.cc
  src/planner.cc
  src/room_progress.cc
  src/target_memory.cc
  src/trajectory_terms.cc
)
# Utility of the DSG's entities (thesis eq. 7.17-7.31).
set(DSGX_PLANNER_UTILITY_SOURCES
  src/utility_block_masks.cc
  src/utility_blocks.cc
  src/utility_config.cc
  src/utility_evaluator.cc
  src/utility_inputs.cc
  src/utility_region_voxels.cc
  src/utility_regions.cc
  src/utility_segments.cc
  src/utility_terms.cc
)
# Viewpoints, TSP, paths (places graph, OMPL, footprint).
set(DSGX_PLANNER_NAVIGATION_SOURCES
  src/navigator.cc
  src/ompl_planner_2d.cc
  src/place_paths.cc
  src/traversability.cc
  src/tsp.cc
  src/viewpoints.cc
  src/visibility.cc
)
add_library(dsgx_planner
  ${DSGX_PLANNER_CORE_SOURCES}
  ${DSGX_PLANNER_UTILITY_SOURCES}
  ${DSGX_PLANNER_NAVIGATION_SOURCES}
)
add_library(dsgx::planner ALIAS dsgx_planner)
target_include_directories(dsgx_planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_planner PUBLIC dsgx::core dsgx::dsg dsgx::places dsgx::mesh dsgx::rooms dsgx::spectral dsgx::builder Eigen3::Eigen)
# OMPL stays inside planner/src (navigator's RRT-Connect wrapper). Debian's omplConfig also lists
# Boost's -dev libraries, which libompl.so already links itself: link libompl alone.
find_library(DSGX_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIR} NO_DEFAULT_PATH REQUIRED)
target_include_directories(dsgx_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(dsgx_planner PRIVATE ${DSGX_OMPL_LIBRARY} dsgx::render)
dsgx_target_warnings(dsgx_planner)
