// The integrator's vector and matrix kernels (common/sim/sundials_kernels.h) against SUNDIALS'
// own serial and dense implementations, bit for bit: every special case of the linear sum
// (coefficients ±1, equal, opposite, general) with the result in a third vector or in either
// operand, the elementwise operations and the reductions, on random vectors with zeros,
// signed zeros and mixed scales; and clones keep the kernels.
#include "common/sim/sundials_kernels.h"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <sundials/sundials_context.h>

namespace tcopt::sim {
namespace {

class SundialsKernels : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &context_), 0); }
  void TearDown() override {
    for (N_Vector v : vectors_) N_VDestroy(v);
    SUNContext_Free(&context_);
  }

  // A vector of length n with random entries: zeros (both signs), ±1, and values over
  // twelve orders of magnitude.
  N_Vector random_vector(sunindextype n, bool optimised) {
    N_Vector v = N_VNew_Serial(n, context_);
    vectors_.push_back(v);
    if (optimised) use_optimised_vector_kernels(v);
    double* d = N_VGetArrayPointer(v);
    for (sunindextype i = 0; i < n; ++i) {
      const double u = uniform_(rng_);
      if (u < 0.05) {
        d[i] = 0.0;
      } else if (u < 0.1) {
        d[i] = -0.0;
      } else if (u < 0.15) {
        d[i] = u < 0.125 ? 1.0 : -1.0;
      } else {
        d[i] = (uniform_(rng_) - 0.5) * std::pow(10.0, 12.0 * uniform_(rng_) - 6.0);
      }
    }
    return v;
  }

  // The same entries in a vector with the other kernels.
  N_Vector twin(N_Vector v, bool optimised) {
    const sunindextype n = N_VGetLength(v);
    N_Vector w = N_VNew_Serial(n, context_);
    vectors_.push_back(w);
    if (optimised) use_optimised_vector_kernels(w);
    std::memcpy(N_VGetArrayPointer(w), N_VGetArrayPointer(v), sizeof(double) * n);
    return w;
  }

  static bool same_bits(N_Vector a, N_Vector b) {
    return std::memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b),
                       sizeof(double) * N_VGetLength(a)) == 0;
  }
  static bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

  SUNContext context_ = nullptr;
  std::vector<N_Vector> vectors_;
  std::mt19937_64 rng_{2026};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

TEST_F(SundialsKernels, LinearSumInEveryCaseAndAliasing) {
  const double r = 0.37, s = -2.9e-3;
  const std::vector<std::pair<double, double>> coefficients = {
      {1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}, {1.0, r},   {r, 1.0},   {-1.0, r},  {r, -1.0},
      {r, r},     {r, -r},     {r, s},      {0.0, r},   {r, 0.0},   {0.0, 0.0}, {-1.0, -1.0},
      {1.0, 0.0}, {0.0, 1.0},  {-r, -r},    {s, 1e300}, {-1.0, 1.0}};
  for (const sunindextype n : {1, 3, 36, 37}) {
    for (const auto& [a, b] : coefficients) {
      for (int into = 0; into < 3; ++into) {  // z separate, z = x, z = y
        N_Vector x0 = random_vector(n, false), y0 = random_vector(n, false);
        N_Vector x1 = twin(x0, true), y1 = twin(y0, true);
        N_Vector z0 = into == 0 ? random_vector(n, false) : into == 1 ? x0 : y0;
        N_Vector z1 = into == 0 ? twin(z0, true) : into == 1 ? x1 : y1;
        N_VLinearSum_Serial(a, x0, b, y0, z0);
        N_VLinearSum(a, x1, b, y1, z1);
        EXPECT_TRUE(same_bits(z0, z1)) << "n " << n << " a " << a << " b " << b << " into " << into;
      }
    }
  }
}

TEST_F(SundialsKernels, ElementwiseOperationsAndReductions) {
  for (const sunindextype n : {1, 2, 36, 41}) {
    for (int trial = 0; trial < 20; ++trial) {
      N_Vector x0 = random_vector(n, false), y0 = random_vector(n, false);
      N_Vector x1 = twin(x0, true), y1 = twin(y0, true);
      N_Vector z0 = random_vector(n, false), z1 = twin(z0, true);
      for (const double c : {1.0, -1.0, 0.0, 0.731, -4.5e7}) {
        N_VScale_Serial(c, x0, z0);
        N_VScale(c, x1, z1);
        EXPECT_TRUE(same_bits(z0, z1)) << "scale " << c;
        N_Vector xs0 = twin(x0, false), xs1 = twin(x0, true);
        N_VScale_Serial(c, xs0, xs0);  // in place
        N_VScale(c, xs1, xs1);
        EXPECT_TRUE(same_bits(xs0, xs1)) << "scale in place " << c;
        N_VConst_Serial(c, z0);
        N_VConst(c, z1);
        EXPECT_TRUE(same_bits(z0, z1));
        N_VAddConst_Serial(x0, c, z0);
        N_VAddConst(x1, c, z1);
        EXPECT_TRUE(same_bits(z0, z1));
      }
      N_VProd_Serial(x0, y0, z0);
      N_VProd(x1, y1, z1);
      EXPECT_TRUE(same_bits(z0, z1));
      N_VDiv_Serial(x0, y0, z0);
      N_VDiv(x1, y1, z1);
      EXPECT_TRUE(same_bits(z0, z1));
      N_VAbs_Serial(x0, z0);
      N_VAbs(x1, z1);
      EXPECT_TRUE(same_bits(z0, z1));
      N_VInv_Serial(x0, z0);
      N_VInv(x1, z1);
      EXPECT_TRUE(same_bits(z0, z1));
      EXPECT_TRUE(same_bits(N_VDotProd_Serial(x0, y0), N_VDotProd(x1, y1)));
      EXPECT_TRUE(same_bits(N_VMaxNorm_Serial(x0), N_VMaxNorm(x1)));
      EXPECT_TRUE(same_bits(N_VMin_Serial(x0), N_VMin(x1)));
      EXPECT_TRUE(same_bits(N_VWrmsNorm_Serial(x0, y0), N_VWrmsNorm(x1, y1)));
      EXPECT_TRUE(same_bits(N_VWSqrSumLocal_Serial(x0, y0), N_VWSqrSumLocal(x1, y1)));
    }
  }
  // A zero norm stays +0 (SUNDIALS' square root of a non-positive sum).
  N_Vector zero0 = N_VNew_Serial(4, context_), zero1 = N_VNew_Serial(4, context_);
  vectors_.push_back(zero0);
  vectors_.push_back(zero1);
  use_optimised_vector_kernels(zero1);
  N_VConst_Serial(-0.0, zero0);
  N_VConst(-0.0, zero1);
  EXPECT_TRUE(same_bits(N_VWrmsNorm_Serial(zero0, zero0), N_VWrmsNorm(zero1, zero1)));
}

TEST_F(SundialsKernels, ClonesKeepTheKernels) {
  N_Vector v = random_vector(5, true);
  N_Vector clone = N_VClone(v);
  vectors_.push_back(clone);
  EXPECT_EQ(clone->ops->nvlinearsum, v->ops->nvlinearsum);
  EXPECT_NE(clone->ops->nvlinearsum, &N_VLinearSum_Serial);
  EXPECT_EQ(clone->ops->nvwrmsnorm, v->ops->nvwrmsnorm);

  SUNMatrix a = SUNDenseMatrix(3, 3, context_);
  use_optimised_matrix_kernels(a);
  SUNMatrix b = SUNMatClone(a);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->ops->copy, a->ops->copy);
  EXPECT_NE(b->ops->copy, &SUNMatCopy_Dense);
  EXPECT_EQ(b->ops->scaleaddi, a->ops->scaleaddi);
  SUNMatDestroy(b);
  SUNMatDestroy(a);
}

TEST_F(SundialsKernels, MatrixCopyZeroAndScaleAddIdentity) {
  std::uniform_real_distribution<double> entry(-1e3, 1e3);
  for (const sunindextype n : {1, 7, 36}) {
    SUNMatrix theirs = SUNDenseMatrix(n, n, context_), ours = SUNDenseMatrix(n, n, context_);
    SUNMatrix copy_theirs = SUNDenseMatrix(n, n, context_),
              copy_ours = SUNDenseMatrix(n, n, context_);
    use_optimised_matrix_kernels(ours);
    use_optimised_matrix_kernels(copy_ours);
    const auto same = [n](SUNMatrix p, SUNMatrix q) {
      return std::memcmp(SUNDenseMatrix_Data(p), SUNDenseMatrix_Data(q), sizeof(double) * n * n) ==
             0;
    };
    for (sunindextype k = 0; k < n * n; ++k) {
      SUNDenseMatrix_Data(theirs)[k] = SUNDenseMatrix_Data(ours)[k] = entry(rng_);
    }
    EXPECT_EQ(SUNMatCopy_Dense(theirs, copy_theirs), SUNMAT_SUCCESS);
    EXPECT_EQ(SUNMatCopy(ours, copy_ours), SUNMAT_SUCCESS);
    EXPECT_TRUE(same(copy_theirs, copy_ours));
    EXPECT_TRUE(same(copy_ours, ours));
    for (const double c : {-0.0137, 1.0, 0.0}) {
      EXPECT_EQ(SUNMatScaleAddI_Dense(c, theirs), SUNMAT_SUCCESS);
      EXPECT_EQ(SUNMatScaleAddI(c, ours), SUNMAT_SUCCESS);
      EXPECT_TRUE(same(theirs, ours)) << n << " c " << c;
    }
    EXPECT_EQ(SUNMatZero(ours), SUNMAT_SUCCESS);
    EXPECT_EQ(SUNMatZero_Dense(theirs), SUNMAT_SUCCESS);
    EXPECT_TRUE(same(theirs, ours));
    // Matrices of other shapes are not copied into each other.
    SUNMatrix other = SUNDenseMatrix(n + 1, n, context_);
    EXPECT_EQ(SUNMatCopy(ours, other), SUNMAT_ILL_INPUT);
    for (SUNMatrix m : {theirs, ours, copy_theirs, copy_ours, other}) SUNMatDestroy(m);
  }
}

}  // namespace
}  // namespace tcopt::sim
