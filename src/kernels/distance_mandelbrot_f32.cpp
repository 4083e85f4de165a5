// src/kernels/distance_mandelbrot_f32.cpp: the Highway kernels for Mandelbrot sets in float.
// One translation unit per (formula, precision) so that they compile in parallel.
#define QJULIA_KERNEL_T float
#define QJULIA_KERNEL_MANDELBROT 1
#define QJULIA_KERNEL_NAME EvaluateMandelbrotF32
#define QJULIA_KERNEL_ENTRY evaluateMandelbrotF32
#include "src/kernels/distance_entry.h"
