# `dsgx compare`: the app's comparison sources are built into these tests directly (the app is
# an executable, not a library).
set(_compare_sources
  ${PROJECT_SOURCE_DIR}/app/compare_manifest.cc
  ${PROJECT_SOURCE_DIR}/app/compare_plots.cc
  ${PROJECT_SOURCE_DIR}/app/compare_pool.cc
  ${PROJECT_SOURCE_DIR}/app/compare_table.cc
  ${PROJECT_SOURCE_DIR}/app/coverage_plot.cc
)
set(_compare_libs dsgx::core dsgx::builder fmt::fmt OpenCV::imgcodecs OpenCV::imgproc)

dsgx_add_test(test_compare
  SOURCES compare_manifest_test.cc compare_plots_test.cc compare_pool_test.cc
          compare_table_test.cc ${_compare_sources}
  LIBS ${_compare_libs})
target_include_directories(test_compare PRIVATE ${PROJECT_SOURCE_DIR}/app)

# The real binary end to end; only the manifest and table readers are linked in.
dsgx_add_test(test_compare_e2e
  SOURCES compare_e2e_test.cc ${PROJECT_SOURCE_DIR}/app/compare_manifest.cc
          ${PROJECT_SOURCE_DIR}/app/compare_table.cc
  LIBS dsgx::core fmt::fmt
  LABELS long)
target_include_directories(test_compare_e2e PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_compile_definitions(test_compare_e2e PRIVATE DSGX_BIN="$<TARGET_FILE:dsgx>")
add_dependencies(test_compare_e2e dsgx)

# Bad input at the command line: exit code 2 and a message naming the file, line or key.
dsgx_add_test(test_cli_errors SOURCES cli_errors_test.cc LIBS)
target_compile_definitions(test_cli_errors PRIVATE DSGX_BIN="$<TARGET_FILE:dsgx>")
add_dependencies(test_cli_errors dsgx)

# The planner factory's configuration (planner_factory.cc and the config document built in).
dsgx_add_test(test_planner_factory
  SOURCES planner_factory_test.cc ${PROJECT_SOURCE_DIR}/app/config_document.cc
          ${PROJECT_SOURCE_DIR}/app/planner_factory.cc
  LIBS dsgx::core dsgx::mesh dsgx::render dsgx::builder dsgx::eval dsgx::planner
       dsgx::baselines dsgx::ssmi dsgx::render_gl CLI11::CLI11 fmt::fmt)
target_include_directories(test_planner_factory PRIVATE ${PROJECT_SOURCE_DIR}/app)

# map.png / plan.png: the scale's bounds and a drawn plan of a bundled scene.
dsgx_add_test(test_plan_image
  SOURCES plan_image_test.cc ${PROJECT_SOURCE_DIR}/app/plan_image.cc
  LIBS dsgx::core dsgx::dsg dsgx::mesh dsgx::render OpenCV::imgcodecs OpenCV::imgproc)
target_include_directories(test_plan_image PRIVATE ${PROJECT_SOURCE_DIR}/app)
