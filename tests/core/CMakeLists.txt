dsgx_add_test(test_core SOURCES test_color.cc test_config.cc test_io_timing.cc test_log.cc LIBS dsgx::core)
