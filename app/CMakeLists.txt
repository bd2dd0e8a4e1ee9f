# The dsgx command-line tool.
add_executable(dsgx
  cmd_config.cc
  cmd_eval.cc
  cmd_explore.cc
  cmd_render.cc
  cmd_scene.cc
  cmd_spectral.cc
  cmd_test.cc
  config_document.cc
  main.cc
  plan_image.cc
)
configure_file(${PROJECT_SOURCE_DIR}/cmake/build_dir.h.in
               ${CMAKE_BINARY_DIR}/generated/dsgx/build_dir.h @ONLY)
target_link_libraries(dsgx PRIVATE dsgx::core dsgx::mesh dsgx::render dsgx::places dsgx::spectral_tools dsgx::eval
                                   CLI11::CLI11 fmt::fmt
                                   OpenCV::imgcodecs)
dsgx_target_warnings(dsgx)
set_target_properties(dsgx PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
