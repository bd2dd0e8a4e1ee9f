dsgx_add_test(test_objects SOURCES test_clustering.cc test_floor_completion.cc test_object_extractor.cc
              test_place_attachment.cc
              test_row_split.cc
              LIBS dsgx::objects dsgx::places dsgx::mesh dsgx::dsg)
dsgx_add_test(test_objects_studio SOURCES test_objects_studio.cc
              LIBS dsgx::objects dsgx::places dsgx::render dsgx::mesh dsgx::dsg LABELS long)
