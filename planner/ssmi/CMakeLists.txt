# dsgx::ssmi — the SSMI exploration baseline (Asgharivaskasi & Atanasov): a multi-class semantic
# octree on OctoMap, frontiers on its 2D projection (OpenCV), closed-form Shannon MI along rays.
# OctoMap stays inside src/. Keep the source list alphabetical.
add_library(dsgx_ssmi
  src/frontier_grid.cc
  src/mutual_information.cc
  src/semantic_octree.cc
  src/ssmi_planner.cc
)
add_library(dsgx::ssmi ALIAS dsgx_ssmi)
target_include_directories(dsgx_ssmi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_ssmi PUBLIC dsgx::planner dsgx::render dsgx::core Eigen3::Eigen OpenCV::core
                                PRIVATE OpenCV::imgproc fmt::fmt ${OCTOMAP_LIBRARIES})
target_include_directories(dsgx_ssmi SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
dsgx_target_warnings(dsgx_ssmi)
