#pragma once

// The integrator's vector and dense-matrix kernels, compiled with the project's optimisation:
// Debian 12's SUNDIALS 6.4.1 library is built without optimisation (every value goes through
// the stack), so its serial N_Vector operations and dense-matrix copies cost 15-20 times the
// instructions of an optimised loop; with 36 states they were a fifth of a rough seed-route
// job (docs/model.md Sec. 9). Every replacement does the arithmetic of SUNDIALS' own, element
// for element and sum for sum in the same order (its special cases of a linear sum too), so
// the results are the same bits; the file is compiled without contraction into fused
// multiply-adds (tests/sim/sundials_kernels_test.cc checks against the library's functions).

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace tcopt::sim {

/// Replaces the elementwise operations and norms of a serial N_Vector (linear sum, constant,
/// product, quotient, scale, absolute value, reciprocal, added constant, dot product, max
/// norm, weighted RMS norm and its local sum of squares, minimum) in its operation table.
/// Vectors cloned from it afterwards (all of CVODE's) inherit the replacements.
void use_optimised_vector_kernels(N_Vector serial_vector);

/// Replaces the zero, copy and c·A + I operations of a dense SUNMatrix; matrices cloned from it
/// afterwards inherit them.
void use_optimised_matrix_kernels(SUNMatrix dense_matrix);

}  // namespace tcopt::sim
