# kernels: the scalar reference and the Highway SIMD kernels behind <qjulia/kernels.h>. Installed
# and exported as qjulia::kernels, so it links no other room.
# The four distance_*.cpp files each compile every Highway target (foreach_target.h); they are
# split by formula and precision so the build runs them in parallel.
qjulia_add_room(kernels
    SOURCES kernels.cpp distance_julia_f32.cpp distance_julia_f64.cpp distance_mandelbrot_f32.cpp
            distance_mandelbrot_f64.cpp gradient_orbit.cpp
    PRIVATE hwy::hwy)
set_target_properties(qjulia_kernels PROPERTIES EXPORT_NAME kernels)
# The SIMD dual-number orbit must round as the scalar Dual3 loop does: no FP contraction.
set_source_files_properties(gradient_orbit.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_compile_definitions(qjulia_kernels PRIVATE ${QJULIA_HWY_DEFINITIONS})
add_library(qjulia::kernels ALIAS qjulia_kernels)
