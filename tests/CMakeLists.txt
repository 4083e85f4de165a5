include(GoogleTest)

# One test binary for every subsystem (STYLE.md), plus CLI tests that run the real binary.
add_executable(qjulia_tests
    quaternion_test.cpp
    rotation_test.cpp
    interpolation_test.cpp
    vec_test.cpp
    kernels_test.cpp
    kernels_de_test.cpp
    scene_test.cpp
    render_test.cpp
    io_test.cpp
    golden_test.cpp
    exactness_test.cpp
    anim_test.cpp)
target_include_directories(qjulia_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_tests PRIVATE qjulia_render qjulia_kernels qjulia_math GTest::gtest_main
                                           hwy::hwy TBB::tbb fmt::fmt)
target_compile_definitions(qjulia_tests PRIVATE QJULIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HWY_WANT_AVX3_DL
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

# ---- qjulia render, for real -----------------------------------------------------------------
set(render_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_render)
file(MAKE_DIRECTORY ${render_dir})
file(WRITE ${render_dir}/bad_key.toml "[fractal]\nmax_iteration = 3\n")
file(WRITE ${render_dir}/bad_value.toml "[image]\nwidth = 0\n")
file(WRITE ${render_dir}/garbage.toml "= not toml [[[ \"unterminated")
add_test(NAME cli.render_writes_exr_and_png
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${PROJECT_SOURCE_DIR}/scenes/default.toml|-o|${render_dir}/ok.exr|--preview|${render_dir}/ok.png|--width|32|--height|24|-q"
                 -DEXPECTED=0 -DMUST_EXIST=${render_dir}/ok.exr|${render_dir}/ok.png
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.render_writes_exr_and_png PROPERTIES FIXTURES_SETUP rendered_exr
    PASS_REGULAR_EXPRESSION "32x24 \\(1 spp\\) in [0-9.]+ s: [0-9.]+ Mpixel/s, [0-9.]+ Giter/s, kernel")
foreach(case bad_key bad_value garbage)
    add_test(NAME cli.render_rejects_${case}
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                     "-DARGS=render|${render_dir}/${case}.toml|-o|${render_dir}/${case}.exr|-q"
                     -DEXPECTED=2 -DMUST_NOT_EXIST=${render_dir}/${case}.exr
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endforeach()
set_tests_properties(cli.render_rejects_bad_key PROPERTIES
    PASS_REGULAR_EXPRESSION "bad_key.toml:2:1: 'fractal.max_iteration': unknown key; did you mean 'max_iterations'")
add_test(NAME cli.render_missing_scene
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${render_dir}/no_such.toml|-q" -DEXPECTED=2
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.render_unknown_extension
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${PROJECT_SOURCE_DIR}/scenes/default.toml|-o|${render_dir}/x.bmpx|-q"
                 -DEXPECTED=2 -DMUST_NOT_EXIST=${render_dir}/x.bmpx
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.render_missing_output_directory
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${PROJECT_SOURCE_DIR}/scenes/default.toml|-o|${render_dir}/nowhere/x.exr|--width|8|--height|8|-q"
                 -DEXPECTED=1 -DMUST_NOT_EXIST=${render_dir}/nowhere/x.exr
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.render_bad_kernel
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${PROJECT_SOURCE_DIR}/scenes/default.toml|--kernel|AVX9000|-q"
                 -DEXPECTED=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)

# The EXR the binary wrote, read back with OpenImageIO's iinfo: channels and metadata.
find_program(IINFO iinfo REQUIRED)
add_test(NAME cli.render_exr_channels_and_metadata COMMAND ${IINFO} -v ${render_dir}/ok.exr)
set_tests_properties(cli.render_exr_channels_and_metadata PROPERTIES FIXTURES_REQUIRED rendered_exr
    PASS_REGULAR_EXPRESSION "R \\(half\\).*Z \\(float\\).*N\\.X \\(float\\).*compression: \"zip\".*qjulia:kernel.*qjulia:sceneHash: \"[0-9a-f]+\".*qjulia:version")
add_test(NAME cli.render_crop
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${PROJECT_SOURCE_DIR}/scenes/default.toml|-o|${render_dir}/crop.exr|--width|40|--height|30|--crop|8|4|24|20|-q"
                 -DEXPECTED=0 -DMUST_EXIST=${render_dir}/crop.exr
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.render_crop PROPERTIES FIXTURES_SETUP cropped_exr)
add_test(NAME cli.render_crop_data_window COMMAND ${IINFO} -v ${render_dir}/crop.exr)
set_tests_properties(cli.render_crop_data_window PROPERTIES FIXTURES_REQUIRED cropped_exr
    PASS_REGULAR_EXPRESSION "16 x +16.*pixel data origin: x=8, y=4.*full/display size: 40 x 30")

# ---- qjulia animate, for real ----------------------------------------------------------------
find_program(IDIFF idiff REQUIRED)
add_test(NAME cli.animate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/animate_cli_test.sh $<TARGET_FILE:qjulia>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_animate)
set_tests_properties(cli.animate PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed" TIMEOUT 300)

# A job array on a real, private Slurm cluster (munged, slurmctld, slurmd on localhost):
# `ctest -L slurm` runs it alone. scripts/install-deps.sh installs slurm-wlm and munge.
add_test(NAME slurm.job_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:qjulia>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(slurm.job_array PROPERTIES LABELS slurm TIMEOUT 600 RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "the --resume resubmission completed the sequence")
