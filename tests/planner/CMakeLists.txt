dsgx_add_test(test_planner_utility SOURCES test_utility.cc LIBS dsgx::planner)
dsgx_add_test(test_planner_tsp SOURCES test_tsp.cc LIBS dsgx::planner)
dsgx_add_test(test_planner_trajectory_terms SOURCES test_trajectory_terms.cc LIBS dsgx::planner)
dsgx_add_test(test_planner_paths SOURCES test_paths.cc LIBS dsgx::planner)
dsgx_add_test(test_planner_viewpoints SOURCES test_viewpoints.cc LIBS dsgx::planner dsgx::render)
target_include_directories(test_planner_viewpoints PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
dsgx_add_test(test_planner_exploration SOURCES test_exploration.cc
              LIBS dsgx::planner dsgx::builder dsgx::eval dsgx::mesh LABELS long)
