# dsgx::objects — the objects layer of the scene graph: Euclidean clustering of the labelled
# surface voxels of each object class, CGAL oriented boxes, incremental node matching and
# merging, attachment to the nearest place. Keep the source list alphabetical.
add_library(dsgx_objects
  src/euclidean_clustering.cc
  src/floor_completion.cc
  src/object_attributes.cc
  src/object_extractor.cc
  src/objects_config.cc
  src/place_attachment.cc
  src/row_split.cc
  src/surface_voxels.cc
  src/wall_completion.cc
)
add_library(dsgx::objects ALIAS dsgx_objects)
target_include_directories(dsgx_objects PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_objects PUBLIC dsgx::core dsgx::dsg dsgx::mesh dsgx::places Eigen3::Eigen)
dsgx_target_warnings(dsgx_objects)
