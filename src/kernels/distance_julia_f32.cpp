// src/kernels/distance_julia_f32.cpp: the Highway kernels for Julia sets in float.
// One translation unit per (formula, precision) so that they compile in parallel.
#define QJULIA_KERNEL_T float
#define QJULIA_KERNEL_MANDELBROT 0
#define QJULIA_KERNEL_NAME EvaluateJuliaF32
#define QJULIA_KERNEL_ENTRY evaluateJuliaF32
#include "src/kernels/distance_entry.h"
