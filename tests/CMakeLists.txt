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
    scene_fuzz_test.cpp
    beams_test.cpp
    render_test.cpp
    marcher_test.cpp
    io_test.cpp
    exr_encoding_test.cpp
    golden_test.cpp
    exactness_test.cpp
    anim_test.cpp
    sequence_test.cpp
    cmd_test.cpp
    robustness_test.cpp
    mesh_test.cpp
    embree_test.cpp
    lighting_test.cpp
    compositing_test.cpp
    explore_test.cpp)
target_include_directories(qjulia_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_tests PRIVATE qjulia_cmd qjulia_math GTest::gtest_main OpenImageIO::OpenImageIO
                                           hwy::hwy TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
                                           PkgConfig::ISAL PkgConfig::LIBDEFLATE)
target_compile_definitions(qjulia_tests PRIVATE QJULIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${QJULIA_HWY_DEFINITIONS})
gtest_discover_tests(qjulia_tests DISCOVERY_TIMEOUT 60)

# ---- CLI tests: the real binary --------------------------------------------------------------
add_test(NAME cli.version COMMAND qjulia --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^${PROJECT_VERSION}")
add_test(NAME cli.info COMMAND qjulia info)
set_tests_properties(cli.info PROPERTIES
    PASS_REGULAR_EXPRESSION "qjulia ${PROJECT_VERSION}.*SIMD targets.*Kernels: scalar auto.*Embree 3\\.[0-9]+\\.[0-9]+.*OpenImageIO 2\\.[0-9]+.*oneTBB")
# libhwy's static initialiser calls hwy::platform::TimerResolution, and the binary's own
# definition (src/cmd/hwy_timer.cpp) must be what it reaches: the dynamic linker says which. (A
# later libhwy that no longer makes the call fails this test; the file can go then.)
add_test(NAME cli.hwy_timer_calibration_skipped
         COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=bindings $<TARGET_FILE:qjulia> --version)
set_tests_properties(cli.hwy_timer_calibration_skipped PROPERTIES PASS_REGULAR_EXPRESSION
    "libhwy[^\n]* to [^\n]*qjulia \\[0\\]: normal symbol `_ZN3hwy8platform15TimerResolutionEv'")
add_test(NAME cli.no_subcommand
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia> -DEXPECTED=2
                 "-DSTDERR_REGEX=A subcommand is required.*--help"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME cli.help_ends_with_an_example COMMAND qjulia render --help)
set_tests_properties(cli.help_ends_with_an_example PROPERTIES
    PASS_REGULAR_EXPRESSION "Example:.*qjulia render scenes/default.toml.*man qjulia")
add_test(NAME cli.unknown_flag_exit_code
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia> -DARGS=info|--no-such-flag
                 -DEXPECTED=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)

# ---- qjulia render, for real -----------------------------------------------------------------
set(render_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_render)
file(MAKE_DIRECTORY ${render_dir})
file(WRITE ${render_dir}/bad_key.toml "[fractal]\nmax_iteration = 3\n")
file(WRITE ${render_dir}/bad_value.toml "[image]\nwidth = 0\n")
file(WRITE ${render_dir}/garbage.toml "= not toml [[[ \"unterminated")
# A scene without `samples` samples adaptively, and the summary says how much it took.
add_test(NAME cli.render_summary_reports_adaptive_samples
         COMMAND qjulia render ${PROJECT_SOURCE_DIR}/scenes/julia-lace.toml
                 -o ${render_dir}/adaptive.png --width 48 --height 32)
set_tests_properties(cli.render_summary_reports_adaptive_samples PROPERTIES
    PASS_REGULAR_EXPRESSION "48x32 \\(4-16 spp adaptive, [4-9]\\.[0-9] on average\\)")
add_test(NAME cli.render_writes_exr_and_png
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia>
                 "-DARGS=render|${PROJECT_SOURCE_DIR}/scenes/default.toml|-o|${render_dir}/ok.exr|--preview|${render_dir}/ok.png|--width|32|--height|24|-q"
                 -DEXPECTED=0 -DMUST_EXIST=${render_dir}/ok.exr|${render_dir}/ok.png
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(cli.render_writes_exr_and_png PROPERTIES FIXTURES_SETUP rendered_exr
    PASS_REGULAR_EXPRESSION "32x24 \\(4-16 spp adaptive, [0-9.]+ on average\\) in [0-9.]+ s \\(\\+[0-9.]+ s writing\\): [0-9.]+ Mpixel/s, [0-9.]+ Giter/s, kernel")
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

# Interruption and faults: SIGINT/SIGTERM, two writers of one path, a full disk.
add_test(NAME cli.reliability
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_cli_test.sh $<TARGET_FILE:qjulia>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_reliability)
set_tests_properties(cli.reliability PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed"
    TIMEOUT 300)

# A job array on a real, private Slurm cluster (munged, slurmctld, slurmd on localhost):
# `ctest -L slurm` runs it alone. scripts/install-deps.sh installs slurm-wlm and munge.
add_test(NAME slurm.job_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:qjulia>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(slurm.job_array PROPERTIES LABELS slurm TIMEOUT 600 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77
    PASS_REGULAR_EXPRESSION "the --resume resubmission completed the sequence")

# ---- Bad input, class by class ---------------------------------------------------------------
# Each case: a scene file's content (or a path), the exit code, and what stderr must say. The
# output file must not exist afterwards.
set(bad_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_bad)
file(MAKE_DIRECTORY ${bad_dir} ${bad_dir}/a_directory.toml ${bad_dir}/out_is_a_dir.exr)
file(WRITE ${bad_dir}/empty.toml "")
file(WRITE ${bad_dir}/huge_float.toml "[fractal]\nbailout = 1e400\n")
file(WRITE ${bad_dir}/huge_integer.toml "[image]\nwidth = 99999999999999999999\n")
file(WRITE ${bad_dir}/nan.toml "[fractal]\nbailout = nan\n")
file(WRITE ${bad_dir}/infinity.toml "[camera]\nfov = inf\n")
file(WRITE ${bad_dir}/negative_size.toml "[image]\nwidth = -5\n")
file(WRITE ${bad_dir}/zero_size.toml "[image]\nheight = 0\n")
file(WRITE ${bad_dir}/samples_zero.toml "[image]\nsamples = 0\n")
file(WRITE ${bad_dir}/iterations_zero.toml "[fractal]\nmax_iterations = 0\n")
file(WRITE ${bad_dir}/iterations_huge.toml "[fractal]\nmax_iterations = 1000000000\n")
file(WRITE ${bad_dir}/wrong_type.toml "[image]\nwidth = \"wide\"\n")
file(WRITE ${bad_dir}/unknown_key.toml "[camera]\nlook_at = [0, 0, 0]\nfovv = 30\n")
file(WRITE ${bad_dir}/duplicate_key.toml "[image]\nwidth = 64\nwidth = 32\n")
file(WRITE ${bad_dir}/ok.toml "[image]\nwidth = 8\nheight = 8\n")
# Binary garbage and invalid UTF-8, byte for byte.
string(ASCII 255 254 1 2 200 201 xff_bytes)
file(WRITE ${bad_dir}/garbage_binary.toml "${xff_bytes}[image]\n")
file(WRITE ${bad_dir}/truncated.ply "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nelement face 10\nproperty list uchar int vertex_indices\nend_header\n${xff_bytes}")
file(WRITE ${bad_dir}/missing_mesh.toml "[[object]]\ntype = \"mesh\"\npath = \"no_such_mesh.obj\"\n")
file(WRITE ${bad_dir}/corrupt.obj "v 0 0 0\nv 1 0 0\nf 1 2 7\n")
file(WRITE ${bad_dir}/corrupt_mesh.toml "[[object]]\ntype = \"mesh\"\npath = \"corrupt.obj\"\n")
file(WRITE ${bad_dir}/truncated_mesh.toml "[[object]]\ntype = \"mesh\"\npath = \"truncated.ply\"\n")
file(WRITE ${bad_dir}/object_type.toml "[[object]]\ntype = \"sphre\"\n")
file(WRITE ${bad_dir}/object_key.toml "[[object]]\ntype = \"sphere\"\nraduis = 2\n")
string(ASCII 195 40 invalid_utf8)
file(WRITE ${bad_dir}/invalid_utf8.toml "[output]\npath = \"out/${invalid_utf8}.exr\"\n")

# name | scene | extra args, comma-separated | exit code | stderr regex
set(bad_cases
    "missing_file|${bad_dir}/no_such_scene.toml||2|no_such_scene.toml: no such file"
    "a_directory|${bad_dir}/a_directory.toml||2|a_directory.toml: a directory"
    "garbage_binary|${bad_dir}/garbage_binary.toml||2|garbage_binary.toml:1:[0-9]+: "
    "empty_file|${bad_dir}/empty.toml||2|empty.toml:1:1: the scene file is empty"
    "invalid_utf8|${bad_dir}/invalid_utf8.toml||2|invalid_utf8.toml:2:[0-9]+: .*utf-8"
    "huge_float|${bad_dir}/huge_float.toml||2|huge_float.toml:2:[0-9]+: .*1e400"
    "huge_integer|${bad_dir}/huge_integer.toml||2|huge_integer.toml:2:[0-9]+: .*not representable"
    "nan|${bad_dir}/nan.toml||2|nan.toml:2:11: 'fractal.bailout': must be a finite number"
    "infinity|${bad_dir}/infinity.toml||2|infinity.toml:2:7: 'camera.fov': must be a finite number"
    "negative_size|${bad_dir}/negative_size.toml||2|negative_size.toml:2:9: 'image.width': must be in 1..65535"
    "zero_size|${bad_dir}/zero_size.toml||2|zero_size.toml:2:10: 'image.height': must be in 1..65535"
    "samples_zero|${bad_dir}/samples_zero.toml||2|samples_zero.toml:2:11: 'image.samples': must be in 1..4096"
    "iterations_zero|${bad_dir}/iterations_zero.toml||2|iterations_zero.toml:2:18: 'fractal.max_iterations': must be in 1..100000"
    "iterations_huge|${bad_dir}/iterations_huge.toml||2|iterations_huge.toml:2:18: 'fractal.max_iterations': must be in 1..100000, got 1000000000"
    "wrong_type|${bad_dir}/wrong_type.toml||2|wrong_type.toml:2:9: 'image.width': expected an integer"
    "unknown_key|${bad_dir}/unknown_key.toml||2|unknown_key.toml:3:1: 'camera.fovv': unknown key. did you mean 'fov'"
    "duplicate_key|${bad_dir}/duplicate_key.toml||2|duplicate_key.toml:3:[0-9]+: .*redefine.*width"
    "unwritable_directory|${bad_dir}/ok.toml|-o,/proc/qjulia_cannot.exr|1|cannot write /proc/qjulia_cannot.exr"
    "output_is_a_directory|${bad_dir}/ok.toml|-o,${bad_dir}/out_is_a_dir.exr|1|out_is_a_dir.exr: it is a directory"
    "output_under_a_file|${bad_dir}/ok.toml|-o,${bad_dir}/ok.toml/x.exr|1|cannot write .*ok.toml/x.exr"
    "unknown_extension|${bad_dir}/ok.toml|-o,${bad_dir}/x.webpx|2|unknown extension '.webpx'"
    "missing_mesh|${bad_dir}/missing_mesh.toml||2|missing_mesh.toml:3:8: 'object.0.path': cannot use the mesh: .*no_such_mesh.obj:1: no such file"
    "corrupt_mesh|${bad_dir}/corrupt_mesh.toml||2|corrupt_mesh.toml:3:8: 'object.0.path': cannot use the mesh: .*corrupt.obj:3: "
    "truncated_mesh|${bad_dir}/truncated_mesh.toml||2|truncated_mesh.toml:3:8: 'object.0.path': cannot use the mesh: .*truncated.ply:[0-9]+: "
    "object_type|${bad_dir}/object_type.toml||2|object_type.toml:2:8: 'object.0.type': unknown value 'sphre'.*did you mean 'sphere'"
    "object_key|${bad_dir}/object_key.toml||2|object_key.toml:3:1: 'object.0.raduis': unknown key. did you mean 'radius'"
    "bad_memory_limit|${bad_dir}/ok.toml|--memory-limit,lots|2|--memory-limit lots: expected a size"
    "over_memory_limit|${bad_dir}/ok.toml|--width,4000,--height,4000,--memory-limit,1M|2|needs about .* over the memory limit of 1.0 MiB")
foreach(case ${bad_cases})
    string(REPLACE "|" ";" fields "${case}")
    list(GET fields 0 name)
    list(GET fields 1 scene)
    list(GET fields 2 extra)
    list(GET fields 3 code)
    list(GET fields 4 regex)
    string(REPLACE "," "|" extra "${extra}")
    set(out ${bad_dir}/${name}.exr)
    if(extra MATCHES "^-o\\|([^|]+)")
        set(out "${CMAKE_MATCH_1}")
        string(REGEX REPLACE "^-o\\|[^|]+\\|?" "" extra "${extra}")
    endif()
    set(must_not_exist ${out})
    if(name STREQUAL "output_is_a_directory")
        set(must_not_exist ${bad_dir}/out_is_a_dir.exr/x)  # the directory stays a directory
    endif()
    set(args "render|${scene}|-o|${out}|-q")
    if(extra)
        set(args "${args}|${extra}")
    endif()
    add_test(NAME cli.bad_input.${name}
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:qjulia> "-DARGS=${args}"
                     -DEXPECTED=${code} "-DSTDERR_REGEX=${regex}"
                     -DMUST_NOT_EXIST=${must_not_exist}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endforeach()

# ---- Hostile conditions: double signals, closed pipes, FIFOs, NUL paths, huge sizes ----------
add_test(NAME cli.hardening
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hardening_cli_test.sh $<TARGET_FILE:qjulia>
                 ${CMAKE_CURRENT_BINARY_DIR}/hardening)
set_tests_properties(cli.hardening PROPERTIES TIMEOUT 900 PASS_REGULAR_EXPRESSION "hardening: all passed")

# ---- --memory-limit against measured peak RSS --------------------------------------------------
# Not under a sanitizer, whose shadow memory and quarantine are no part of what a user's render
# takes.
if(NOT QJULIA_SANITIZE)
    add_test(NAME cli.memory_limit_bounds_peak_rss
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/memory_cli_test.sh $<TARGET_FILE:qjulia>
                     ${CMAKE_CURRENT_BINARY_DIR}/memory)
    set_tests_properties(cli.memory_limit_bounds_peak_rss PROPERTIES TIMEOUT 600
                         PASS_REGULAR_EXPRESSION "memory: all passed")
endif()

# ---- Formats and the libraries they load -----------------------------------------------------
add_test(NAME cli.formats_and_their_modules
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/formats_cli_test.sh $<TARGET_FILE:qjulia>
                 ${CMAKE_CURRENT_BINARY_DIR}/formats)
set_tests_properties(cli.formats_and_their_modules PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "formats: all passed")

# ---- Images that re-render exactly (--from), 16-bit PNG and TIFF --------------------------------
add_test(NAME cli.compositing_and_render_from
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compositing_cli_test.sh $<TARGET_FILE:qjulia>
                 ${CMAKE_CURRENT_BINARY_DIR}/compositing)
set_tests_properties(cli.compositing_and_render_from PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "compositing: all passed")

# ---- qjulia explore: its API with a real HTTP client, its page in a real browser -------------------
# Debian's python3 (python3-selenium), with Chromium and chromedriver; label "explore".
add_test(NAME explore.api
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/explore/explore_api_test.py
                 $<TARGET_FILE:qjulia> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/explore_api)
set_tests_properties(explore.api PROPERTIES LABELS explore TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "explore API: all checks passed")
add_test(NAME explore.browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/explore/explore_browser_test.py
                 $<TARGET_FILE:qjulia> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/explore_browser)
# The browser renders frames as fast as it can: alone, so that other tests neither slow it nor
# are slowed by it.
set_tests_properties(explore.browser PROPERTIES LABELS explore TIMEOUT 300 RUN_SERIAL TRUE
                     PASS_REGULAR_EXPRESSION "explore browser: all checks passed")

# ---- qjulia-bench honours Google Benchmark's flags ----------------------------------------------
if(TARGET qjulia-bench)
    add_test(NAME bench.honours_google_benchmark_flags
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_flags_test.sh $<TARGET_FILE:qjulia-bench>
                     ${CMAKE_CURRENT_BINARY_DIR}/bench_flags)
    set_tests_properties(bench.honours_google_benchmark_flags PROPERTIES TIMEOUT 120
                         PASS_REGULAR_EXPRESSION "bench flags: all passed")
endif()

# ---- The house: rooms, install, package ------------------------------------------------------
# The room check rejects an include of a room above (here io including render).
set(house_dir ${CMAKE_CURRENT_BINARY_DIR}/house)
file(MAKE_DIRECTORY ${house_dir})
file(WRITE ${house_dir}/upward.cpp "#include \"src/util/atomic_file.h\"\n#include \"src/render/renderer.h\"\n")
add_test(NAME house.rooms_reject_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DROOM=io -DALLOWED=io|util -DFILES=${house_dir}/upward.cpp
                 -DSTAMP=${house_dir}/upward.stamp -P ${PROJECT_SOURCE_DIR}/cmake/check_room_includes.cmake)
set_tests_properties(house.rooms_reject_an_upward_include PROPERTIES
    PASS_REGULAR_EXPRESSION "src/io may include only the rooms it links.*upward.cpp: #include \"src/render/renderer.h\"  \\(room render\\)")
# cmake --install into a temporary prefix; an out-of-tree project finds and links the package.
add_test(NAME house.install_and_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${QJULIA_SANITIZE}")
set_tests_properties(house.install_and_find_package PROPERTIES LABELS install TIMEOUT 600)
