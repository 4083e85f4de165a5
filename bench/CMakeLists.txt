add_executable(qjulia-bench bench_main.cpp table1_bench.cpp kernels_bench.cpp normals_bench.cpp
                            render_bench.cpp write_bench.cpp baseline_bench.cpp)
target_include_directories(qjulia-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia-bench PRIVATE qjulia_cmd qjulia_math benchmark::benchmark
                                           hwy::hwy TBB::tbb fmt::fmt)
target_compile_definitions(qjulia-bench PRIVATE QJULIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${QJULIA_HWY_DEFINITIONS})
