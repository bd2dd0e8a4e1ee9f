dsgx_add_test(test_places_esdf SOURCES test_esdf.cc test_gvd.cc LIBS dsgx::places)
dsgx_add_test(test_places_front_end SOURCES test_front_end.cc test_frontier_layer.cc test_frontier_voxels.cc test_thin_wall.cc LIBS dsgx::places dsgx::render dsgx::mesh)
dsgx_add_test(test_places_map SOURCES test_mesh.cc test_semantics.cc test_tsdf.cc
              LIBS dsgx::places dsgx::mesh TBB::tbb)
dsgx_add_test(test_places_extractor SOURCES test_place_extractor.cc
              LIBS dsgx::places dsgx::dsg dsgx::mesh dsgx::render)
dsgx_add_test(test_places_locator SOURCES test_place_locator.cc LIBS dsgx::places dsgx::dsg)
