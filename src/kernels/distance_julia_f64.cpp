// src/kernels/distance_julia_f64.cpp: the Highway kernels for Julia sets in double.
// One translation unit per (formula, precision) so that they compile in parallel.
#define QJULIA_KERNEL_T double
#define QJULIA_KERNEL_MANDELBROT 0
#define QJULIA_KERNEL_NAME EvaluateJuliaF64
#define QJULIA_KERNEL_ENTRY evaluateJuliaF64
#include "src/kernels/distance_entry.h"
