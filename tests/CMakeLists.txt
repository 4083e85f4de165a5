include(GoogleTest)

# One test binary for every subsystem (STYLE.md), plus CLI tests that run the real binary.
add_executable(qjulia_tests
    quaternion_test.cpp
    rotation_test.cpp
    interpolation_test.cpp
    vec_test.cpp
    kernels_test.cpp
    kernels_de_test.cpp)
target_include_directories(qjulia_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_tests PRIVATE qjulia_kernels qjulia_math GTest::gtest_main hwy::hwy)
target_compile_definitions(qjulia_tests PRIVATE HWY_WANT_AVX3_DL
    "HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")
gtest_discover_tests(qjulia_tests DISCOVERY_TIMEOUT 60)

# ---- CLI tests: the real binary --------------------------------------------------------------
add_test(NAME cli.version COMMAND qjulia --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^${PROJECT_VERSION}")
add_test(NAME cli.info COMMAND qjulia info)
set_tests_properties(cli.info PROPERTIES
    PASS_REGULAR_EXPRESSION "qjulia ${PROJECT_VERSION}.*SIMD targets.*Kernels: scalar auto.*Embree 3\\.[0-9]+\\.[0-9]+.*OpenImageIO 2\\.[0-9]+.*oneTBB")
add_test(NAME cli.no_subcommand COMMAND qjulia)
set_tests_properties(cli.no_subcommand PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.unknown_flag_exit_code
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia> -DARGS=info|--no-such-flag
                 -DEXPECTED=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
