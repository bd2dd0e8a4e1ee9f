dsgx_add_test(test_rooms SOURCES test_object_room_model.cc LIBS dsgx::rooms dsgx::mesh)
