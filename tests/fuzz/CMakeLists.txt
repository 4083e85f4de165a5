# libFuzzer targets, built with clang (-DQJULIA_FUZZ=ON; the `fuzz` preset). Each compiles the
# sources it exercises itself, with -fsanitize=fuzzer,address,undefined, so none of the Highway
# kernels need building for it. `make fuzz` (scripts/fuzz.sh) runs each for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "QJULIA_FUZZ needs clang: configure with the fuzz preset")
endif()
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
               -fno-omit-frame-pointer -g -O1)

add_executable(qjulia_fuzz_scene scene_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/src/scene/scene_loader.cpp
    ${PROJECT_SOURCE_DIR}/src/scene/sequence_loader.cpp
    ${PROJECT_SOURCE_DIR}/src/scene/mesh_loader.cpp
    ${PROJECT_SOURCE_DIR}/src/scene/polygon.cpp
    ${PROJECT_SOURCE_DIR}/src/scene/track.cpp)
target_include_directories(qjulia_fuzz_scene PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_fuzz_scene PRIVATE qjulia_math tomlplusplus::tomlplusplus fmt::fmt)
target_compile_options(qjulia_fuzz_scene PRIVATE ${fuzz_flags})
target_link_options(qjulia_fuzz_scene PRIVATE ${fuzz_flags})

add_executable(qjulia_fuzz_mesh mesh_fuzz.cpp ${PROJECT_SOURCE_DIR}/src/scene/mesh_loader.cpp
    ${PROJECT_SOURCE_DIR}/src/scene/polygon.cpp)
target_include_directories(qjulia_fuzz_mesh PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_fuzz_mesh PRIVATE qjulia_math fmt::fmt)
target_compile_options(qjulia_fuzz_mesh PRIVATE ${fuzz_flags})
target_link_options(qjulia_fuzz_mesh PRIVATE ${fuzz_flags})
