# The dsgx command-line tool.
add_executable(dsgx
  cmd_compare.cc
  cmd_config.cc
  cmd_eval.cc
  cmd_explore.cc
  cmd_map.cc
  cmd_render.cc
  cmd_scene.cc
  cmd_serve.cc
  cmd_spectral.cc
  cmd_test.cc
  cmd_view.cc
  compare_manifest.cc
  compare_plots.cc
  compare_pool.cc
  compare_table.cc
  config_document.cc
  coverage_plot.cc
  main.cc
  plan_image.cc
  planner_factory.cc
  run_outputs.cc
  run_support.cc
  tum_trajectory.cc
)
configure_file(${PROJECT_SOURCE_DIR}/cmake/build_dir.h.in
               ${CMAKE_BINARY_DIR}/generated/dsgx/build_dir.h @ONLY)
target_link_libraries(dsgx PRIVATE dsgx::core dsgx::mesh dsgx::render dsgx::places dsgx::spectral_tools dsgx::eval
                                   dsgx::builder dsgx::planner dsgx::baselines dsgx::ssmi dsgx::render_gl
                                   dsgx::viewer
                                   CLI11::CLI11 fmt::fmt
                                   OpenCV::imgcodecs OpenCV::imgproc)
dsgx_target_warnings(dsgx)
set_target_properties(dsgx PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
