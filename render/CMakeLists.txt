# dsgx::render — the Embree RGB-D + semantics sensor (Embree stays inside src/).
add_library(dsgx_render
  src/camera.cc
  src/embree_scene.cc
  src/frame.cc
  src/frame_io.cc
  src/palette.cc
  src/sensor.cc
  src/tour_visibility.cc
)
add_library(dsgx::render ALIAS dsgx_render)
target_include_directories(dsgx_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_render PUBLIC dsgx::core dsgx::mesh Eigen3::Eigen PRIVATE embree TBB::tbb OpenCV::imgcodecs)
dsgx_target_warnings(dsgx_render)

# dsgx::render_gl — layered 3D pictures of a scene graph, offscreen OpenGL through EGL.
add_subdirectory(gl)
