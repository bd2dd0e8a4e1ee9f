dsgx_add_test(test_eval SOURCES test_assignment.cc test_observed_floor.cc test_metrics.cc
              test_perfect_dsg.cc LIBS dsgx::eval dsgx::mesh dsgx::dsg)
