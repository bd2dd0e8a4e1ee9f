dsgx_add_test(test_planner_tsp SOURCES test_tsp.cc LIBS dsgx::planner)
