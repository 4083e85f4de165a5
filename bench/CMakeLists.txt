add_executable(qjulia-bench bench_main.cpp table1_bench.cpp kernels_bench.cpp normals_bench.cpp
                            render_bench.cpp write_bench.cpp)
target_include_directories(qjulia-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia-bench PRIVATE qjulia_render qjulia_kernels qjulia_math benchmark::benchmark
                                           hwy::hwy TBB::tbb fmt::fmt)
target_compile_definitions(qjulia-bench PRIVATE QJULIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HWY_WANT_AVX3_DL
    "HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")
