# dsgx::render_gl — layered 3D pictures of a scene graph rendered offscreen with OpenGL through
# EGL (no display), labels with FreeType. A separate target so that the sensor library and
# everything linking it stay free of GL, EGL and FreeType (their types stay in src/).
add_library(dsgx_render_gl
  src/egl_context.cc
  src/label_painter.cc
  src/png_output.cc
  src/scene_renderer.cc
  src/view_camera.cc
  src/view_scene.cc
)
add_library(dsgx::render_gl ALIAS dsgx_render_gl)
target_include_directories(dsgx_render_gl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_render_gl
  PUBLIC dsgx::core dsgx::dsg dsgx::mesh dsgx::render Eigen3::Eigen
  PRIVATE OpenGL::EGL OpenGL::OpenGL Freetype::Freetype OpenCV::imgcodecs OpenCV::imgproc)
dsgx_target_warnings(dsgx_render_gl)
