dsgx_add_test(test_baselines_frontier SOURCES test_mesh_frontier.cc
              LIBS dsgx::baselines dsgx::places dsgx::render dsgx::mesh)
dsgx_add_test(test_baselines_explore SOURCES test_baseline_explore.cc
              LIBS dsgx::baselines dsgx::builder dsgx::mesh LABELS long)
