# dsgx::eval — the thesis's Table 7.1 metrics of a DSG against a scene's ground truth
# (rooms, places, objects), the observed-floor rasteriser and a PLY mesh reader.
find_package(Boost 1.68 REQUIRED)  # header-only: maximum_weighted_matching
add_library(dsgx_eval
  src/assignment.cc
  src/metrics.cc
  src/object_metrics.cc
  src/observed_floor.cc
  src/place_metrics.cc
  src/ply_reader.cc
  src/room_metrics.cc
)
add_library(dsgx::eval ALIAS dsgx_eval)
target_include_directories(dsgx_eval PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_eval PUBLIC dsgx::dsg dsgx::mesh dsgx::core Eigen3::Eigen
                                PRIVATE Boost::headers)
dsgx_target_warnings(dsgx_eval)
