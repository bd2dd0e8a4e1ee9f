dsgx_add_test(test_render SOURCES test_sensor.cc LIBS dsgx::render TBB::tbb)
dsgx_add_test(test_render_view SOURCES test_view.cc LIBS dsgx::render_gl)
