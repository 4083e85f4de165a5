# render: the wavefront marcher, the primary cones, the fractals as Embree user geometry, the
# stages of a tile and bands of tiles over threads.
qjulia_add_room(render
    SOURCES beams.cpp fractal_geometry.cpp lighting.cpp marcher.cpp march_update.cpp pixel_sums.cpp
            ray_directions.cpp renderer.cpp sphere_clip.cpp tile.cpp tracing.cpp
    ROOMS util kernels embree
    PUBLIC TBB::tbb
    PRIVATE hwy::hwy)
# The marcher's SIMD update and the rays' SIMD normalisation and clipping (Highway, every target
# like the kernels) must round exactly as the scalar code they replaced did: no FP contraction.
set_source_files_properties(march_update.cpp ray_directions.cpp sphere_clip.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off" COMPILE_DEFINITIONS "${QJULIA_HWY_DEFINITIONS}")
