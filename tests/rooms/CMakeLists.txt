dsgx_add_test(test_rooms
  SOURCES place_fixtures.cc test_object_room_model.cc test_room_finder.cc test_room_labeler.cc
          test_room_oracle.cc
  LIBS dsgx::rooms dsgx::mesh OpenCV::imgproc)
