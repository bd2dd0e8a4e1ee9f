# The DSG back end per frame on the office beside the front end; DSG JSON write speed beside
# nlohmann-json's own dump.
add_executable(bench_dsg bench_dsg.cc)
target_link_libraries(bench_dsg PRIVATE dsgx::builder dsgx::mesh benchmark::benchmark)
dsgx_target_warnings(bench_dsg)
