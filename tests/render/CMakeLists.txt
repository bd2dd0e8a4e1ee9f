dsgx_add_test(test_render SOURCES test_sensor.cc test_tour_visibility.cc LIBS dsgx::render TBB::tbb)
# Leak detection off for this binary (test_view.cc says why: llvmpipe's JIT code keeps a few
# blocks); the launcher's ASAN_OPTIONS would otherwise override the binary's own default.
dsgx_add_test(test_render_view SOURCES test_view.cc LIBS dsgx::render_gl
              ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
