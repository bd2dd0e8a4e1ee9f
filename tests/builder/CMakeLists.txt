dsgx_add_test(test_builder SOURCES test_simulated_agent.cc test_dsg_builder.cc
              LIBS dsgx::builder dsgx::mesh dsgx::render)
dsgx_add_test(test_builder_long SOURCES test_dsg_builder_long.cc
              LIBS dsgx::builder dsgx::mesh dsgx::render LABELS long)
