dsgx_add_test(test_rooms
  SOURCES place_fixtures.cc test_object_room_model.cc test_passage_probe.cc test_room_finder.cc
          test_room_labeler.cc test_room_oracle.cc
  LIBS dsgx::rooms dsgx::mesh dsgx::places dsgx::render OpenCV::imgproc)

# Offline re-segmentation of a run's dsg.json, scored with dsgx's metrics (not a test).
add_executable(rooms_resegment place_fixtures.cc resegment_dsg.cc)
target_link_libraries(rooms_resegment PRIVATE dsgx::rooms dsgx::eval dsgx::dsg dsgx::mesh
                      OpenCV::imgproc)
dsgx_target_warnings(rooms_resegment)
