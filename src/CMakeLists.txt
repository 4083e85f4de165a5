# ---- Kernels: scalar reference and Highway SIMD kernels --------------------------------------
# The four distance_*.cpp files each compile every Highway target (foreach_target.h); they are
# split by formula and precision so the build runs them in parallel.
add_library(qjulia_kernels STATIC
    kernels/kernels.cpp
    kernels/distance_julia_f32.cpp
    kernels/distance_julia_f64.cpp
    kernels/distance_mandelbrot_f32.cpp
    kernels/distance_mandelbrot_f64.cpp
    kernels/gradient_julia.cpp)
target_include_directories(qjulia_kernels PUBLIC ${PROJECT_SOURCE_DIR}/include
                                          PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_kernels PUBLIC qjulia_math PRIVATE hwy::hwy)
# Every x86 target Highway 1.0.3 offers, AVX3_DL (AVX-512 VNNI/VBMI2, Ice Lake and Zen 4 on)
# included. The lane groups hold vectors in structs, which SVE's sizeless types forbid, so the
# SVE family stays off; NEON is the Arm target.
# The SIMD dual-number orbit must round as the scalar Dual3 loop does: no FP contraction.
set_source_files_properties(kernels/gradient_julia.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_compile_definitions(qjulia_kernels PRIVATE
    HWY_WANT_AVX3_DL
    "HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")

# ---- Embree room -----------------------------------------------------------------------------
# The device here; the scene (src/embree/scene.cpp) holds the fractal's marcher, so it is built
# with the renderer below.
add_library(qjulia_embree STATIC embree/device.cpp)
target_include_directories(qjulia_embree PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qjulia_embree PUBLIC embree PRIVATE fmt::fmt)

# ---- Scene reader, renderer, image output ----------------------------------------------------
add_library(qjulia_render STATIC scene/scene_loader.cpp scene/sequence_loader.cpp scene/mesh_loader.cpp
                                 render/beams.cpp render/marcher.cpp render/march_update.cpp render/renderer.cpp render/tile.cpp
                                 embree/scene.cpp io/image_writer.cpp io/half_pack.cpp
                                 io/image_reader.cpp anim/track.cpp anim/frames.cpp
                                 anim/manifest.cpp anim/contact_sheet.cpp)
target_include_directories(qjulia_render PUBLIC ${PROJECT_SOURCE_DIR})
# The marcher's SIMD update (Highway, every target like the kernels) must round exactly as the
# scalar loop it replaced did: no FP contraction into FMAs. The EXR writer's float-to-half
# conversion is Highway too, with the same target list.
set_source_files_properties(render/march_update.cpp io/half_pack.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off"
    COMPILE_DEFINITIONS "HWY_WANT_AVX3_DL;HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")
target_link_libraries(qjulia_render PUBLIC qjulia_kernels qjulia_embree OpenImageIO::OpenImageIO TBB::tbb
                                    PRIVATE hwy::hwy tomlplusplus::tomlplusplus fmt::fmt
                                            nlohmann_json::nlohmann_json)

# ---- Command line ----------------------------------------------------------------------------
add_executable(qjulia cmd/main.cpp cmd/info.cpp cmd/render.cpp cmd/animate.cpp cmd/signals.cpp
                      cmd/memory.cpp)
target_include_directories(qjulia PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(qjulia PRIVATE QJULIA_VERSION="${PROJECT_VERSION}")
target_link_libraries(qjulia PRIVATE qjulia_render qjulia_kernels qjulia_embree OpenImageIO::OpenImageIO
                                     TBB::tbb hwy::hwy CLI11::CLI11 fmt::fmt)
