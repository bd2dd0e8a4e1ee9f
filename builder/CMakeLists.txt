# dsgx::builder — assembles the scene graph from the front end (DsgBuilder: places, objects,
# agent keyframes, rooms, building) and simulates the robot that feeds it (SimulatedAgent).
# Keep the source list alphabetical.
add_library(dsgx_builder
  src/dsg_builder.cc
  src/mapping_session.cc
  src/simulated_agent.cc
)
add_library(dsgx::builder ALIAS dsgx_builder)
target_include_directories(dsgx_builder PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dsgx_builder
  PUBLIC dsgx::core dsgx::dsg dsgx::places dsgx::objects dsgx::rooms dsgx::spectral dsgx::render
         Eigen3::Eigen
)
dsgx_target_warnings(dsgx_builder)
