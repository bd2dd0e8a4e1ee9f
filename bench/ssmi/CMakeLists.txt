# SSMI's MI evaluation: rays/s and candidate paths/s, run-length encoded vs per cell.
add_executable(bench_ssmi bench_ssmi.cc)
target_link_libraries(bench_ssmi PRIVATE dsgx::ssmi dsgx::render dsgx::mesh benchmark::benchmark)
dsgx_target_warnings(bench_ssmi)
