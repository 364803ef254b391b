#include "common/sim/sundials_kernels.h"

#include <cmath>
#include <cstring>

namespace tcopt::sim {
namespace {

// Elementwise loops are cloned for the widest instruction set the processor has: each lane
// does the scalar operation, so every clone gives the same bits (no contraction, see above).
#if defined(__x86_64__)
#define TCOPT_KERNEL_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define TCOPT_KERNEL_CLONES
#endif

sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }
double* data(N_Vector v) { return NV_DATA_S(v); }

// The special cases of SUNDIALS' serial linear sum, in its order of tests: which loop runs
// decides the rounding (c·(x + y) is not c·x + c·y), so they are kept, not merged.
TCOPT_KERNEL_CLONES void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  // y <- a·x + y and x <- b·y + x in place.
  const auto axpy = [n](double c, const double* u, double* w) {
    if (c == 1.0) {
      for (sunindextype i = 0; i < n; ++i) w[i] += u[i];
    } else if (c == -1.0) {
      for (sunindextype i = 0; i < n; ++i) w[i] -= u[i];
    } else {
      for (sunindextype i = 0; i < n; ++i) w[i] += c * u[i];
    }
  };
  if (b == 1.0 && z == y) return axpy(a, xd, data(y));
  if (a == 1.0 && z == x) return axpy(b, yd, data(x));
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  if (const bool first = a == 1.0 && b == -1.0; first || (a == -1.0 && b == 1.0)) {
    const double* minuend = first ? xd : yd;
    const double* subtrahend = first ? yd : xd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = minuend[i] - subtrahend[i];
    return;
  }
  if (const bool first = a == 1.0; first || b == 1.0) {
    const double c = first ? b : a;
    const double* scaled = first ? yd : xd;
    const double* added = first ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * scaled[i] + added[i];
    return;
  }
  if (const bool first = a == -1.0; first || b == -1.0) {
    const double c = first ? b : a;
    const double* scaled = first ? yd : xd;
    const double* subtracted = first ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * scaled[i] - subtracted[i];
    return;
  }
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

TCOPT_KERNEL_CLONES void constant(double c, N_Vector z) {
  const sunindextype n = length(z);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

TCOPT_KERNEL_CLONES void product(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

TCOPT_KERNEL_CLONES void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

TCOPT_KERNEL_CLONES void scale(double c, N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

TCOPT_KERNEL_CLONES void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

TCOPT_KERNEL_CLONES void reciprocal(N_Vector x, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

TCOPT_KERNEL_CLONES void add_constant(N_Vector x, double b, N_Vector z) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

// Sums in index order, as SUNDIALS' (not vectorised: a vector of partial sums would round
// differently).
double dot_product(N_Vector x, N_Vector y) {
  const sunindextype n = length(x);
  const double *xd = data(x), *yd = data(y);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

double max_norm(N_Vector x) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double max = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}

double weighted_square_sum(N_Vector x, N_Vector w) {
  const sunindextype n = length(x);
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

// SUNRsqrt: zero for a non-positive argument.
double weighted_rms_norm(N_Vector x, N_Vector w) {
  const double mean = weighted_square_sum(x, w) / static_cast<double>(length(x));
  return mean <= 0.0 ? 0.0 : std::sqrt(mean);
}

double minimum(N_Vector x) {
  const sunindextype n = length(x);
  const double* xd = data(x);
  double min = xd[0];
  for (sunindextype i = 1; i < n; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

bool dense_and_same_shape(SUNMatrix a, SUNMatrix b) {
  return SUNMatGetID(a) == SUNMATRIX_DENSE && SUNMatGetID(b) == SUNMATRIX_DENSE &&
         SM_ROWS_D(a) == SM_ROWS_D(b) && SM_COLUMNS_D(a) == SM_COLUMNS_D(b);
}

int zero(SUNMatrix a) {
  std::memset(SM_DATA_D(a), 0, sizeof(double) * static_cast<std::size_t>(SM_LDATA_D(a)));
  return SUNMAT_SUCCESS;
}

// B = A (SUNMatCopy's order of arguments).
int copy(SUNMatrix a, SUNMatrix b) {
  if (!dense_and_same_shape(a, b)) return SUNMAT_ILL_INPUT;
  std::memcpy(SM_DATA_D(b), SM_DATA_D(a), sizeof(double) * static_cast<std::size_t>(SM_LDATA_D(a)));
  return SUNMAT_SUCCESS;
}

// A = c·A + I.
int scale_add_identity(double c, SUNMatrix a) {
  const sunindextype rows = SM_ROWS_D(a), columns = SM_COLUMNS_D(a);
  for (sunindextype j = 0; j < columns; ++j) {
    double* column = SM_COLUMN_D(a, j);
    for (sunindextype i = 0; i < rows; ++i) column[i] *= c;
    if (j < rows) column[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

// CVODE's linear-solver interface clones the matrix to keep the Jacobian: the clone gets
// these kernels too.
SUNMatrix clone(SUNMatrix a) {
  SUNMatrix b = SUNMatClone_Dense(a);
  if (b != nullptr) use_optimised_matrix_kernels(b);
  return b;
}

}  // namespace

void use_optimised_vector_kernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = &linear_sum;
  ops->nvconst = &constant;
  ops->nvprod = &product;
  ops->nvdiv = &quotient;
  ops->nvscale = &scale;
  ops->nvabs = &absolute;
  ops->nvinv = &reciprocal;
  ops->nvaddconst = &add_constant;
  ops->nvdotprod = &dot_product;
  ops->nvmaxnorm = &max_norm;
  ops->nvwrmsnorm = &weighted_rms_norm;
  ops->nvmin = &minimum;
  ops->nvwsqrsumlocal = &weighted_square_sum;
  // The local reductions of a serial vector are the global ones.
  ops->nvdotprodlocal = &dot_product;
  ops->nvmaxnormlocal = &max_norm;
  ops->nvminlocal = &minimum;
}

void use_optimised_matrix_kernels(SUNMatrix a) {
  SUNMatrix_Ops ops = a->ops;
  ops->zero = &zero;
  ops->copy = &copy;
  ops->scaleaddi = &scale_add_identity;
  ops->clone = &clone;
}

}  // namespace tcopt::sim
