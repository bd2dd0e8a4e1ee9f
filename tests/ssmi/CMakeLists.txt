dsgx_add_test(test_ssmi_octree SOURCES test_semantic_octree.cc LIBS dsgx::ssmi)
dsgx_add_test(test_ssmi_information SOURCES test_mutual_information.cc LIBS dsgx::ssmi)
dsgx_add_test(test_ssmi_frontiers SOURCES test_frontier_grid.cc LIBS dsgx::ssmi)
dsgx_add_test(test_ssmi_replanning SOURCES test_ssmi_replanning.cc LIBS dsgx::ssmi dsgx::mesh)
dsgx_add_test(test_ssmi_exploration SOURCES test_ssmi_exploration.cc
              LIBS dsgx::ssmi dsgx::builder dsgx::eval dsgx::mesh LABELS long)
