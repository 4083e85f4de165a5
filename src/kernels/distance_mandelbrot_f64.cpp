// src/kernels/distance_mandelbrot_f64.cpp: the Highway kernels for Mandelbrot sets in double.
// One translation unit per (formula, precision) so that they compile in parallel.
#define QJULIA_KERNEL_T double
#define QJULIA_KERNEL_MANDELBROT 1
#define QJULIA_KERNEL_NAME EvaluateMandelbrotF64
#define QJULIA_KERNEL_ENTRY evaluateMandelbrotF64
#include "src/kernels/distance_entry.h"
