# dsgx::rooms — the rooms and building layers of the DSG: room segmentation of the places
# graph by distance filtration, room labels from the objects they contain (P(object | room)),
# one building node. Keep the source list alphabetical.
add_library(dsgx_rooms
  src/object_room_model.cc
  src/object_room_table.cc
  src/passage_probe.cc
  src/room_finder.cc
  src/room_labeler.cc
  src/room_segmentation.cc
  src/rooms_config.cc
)
add_library(dsgx::rooms ALIAS dsgx_rooms)
target_include_directories(dsgx_rooms PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_rooms PUBLIC dsgx::core dsgx::dsg dsgx::mesh dsgx::places Eigen3::Eigen)
dsgx_target_warnings(dsgx_rooms)
