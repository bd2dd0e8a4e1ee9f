# dsgx::places — the metric-semantic voxel map (TSDF, occupancy, semantics, marching-cubes
# mesh, active window), the ESDF / GVD built on it, and the DSG's places layer extracted from
# the GVD. Keep the source list alphabetical.
add_library(dsgx_places
  src/block_selection.cc
  src/esdf_integrator.cc
  src/esdf_oracle.cc
  src/frame_validation.cc
  src/front_end.cc
  src/frontier_layer.cc
  src/frontier_voxels.cc
  src/gvd.cc
  src/map_config.cc
  src/marching_cubes_block.cc
  src/mesh_integrator.cc
  src/mesh_io.cc
  src/observed_area.cc
  src/place_apply.cc
  src/place_clustering.cc
  src/place_edges.cc
  src/place_extractor.cc
  src/place_locator.cc
  src/place_queries.cc
  src/place_region.cc
  src/projection.cc
  src/semantic_mesh.cc
  src/semantic_model.cc
  src/tsdf_integrator.cc
  src/voxel_map.cc
)
add_library(dsgx::places ALIAS dsgx_places)
target_include_directories(dsgx_places PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_places PUBLIC dsgx::core dsgx::dsg dsgx::render Eigen3::Eigen PRIVATE TBB::tbb)
dsgx_target_warnings(dsgx_places)
