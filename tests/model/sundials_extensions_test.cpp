// pmbc's replacements inside SUNDIALS: the project-built serial vector operations
// (fast_nvector.hpp) against nvector_serial's own, and the Eigen dense linear solver
// (eigen_linear_solver.hpp) against SUNLinSol_Dense. [docs/engines.md section 5]
#include <gtest/gtest.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "model/eigen_linear_solver.hpp"
#include "model/fast_nvector.hpp"
#include "model/random.hpp"
#include "model/sundials_raii.hpp"
#include "model/triangular_linear_solver.hpp"

namespace pmbc::model {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

class SundialsExtensions : public ::testing::Test {
 protected:
  NVectorPtr Vector(
      sunindextype n, bool fast, Pcg64Random& rng, double lo = -1.0, double hi = 1.0) {
    NVectorPtr v(N_VNew_Serial(n, ctx_));
    if (fast) UseFastSerialOps(v.get());
    for (double& x : Span(v.get())) x = lo + (hi - lo) * rng.Uniform();
    return v;
  }
  sundials::Context ctx_;
};

// Every replaced operation, through the N_V* dispatch of a fast vector, against the library's
// N_V*_Serial on the same data: elementwise operations bit for bit, sums and norms to a few
// units of rounding (they may add in another order).
TEST_F(SundialsExtensions, FastSerialOpsComputeWhatNvectorSerialDoes) {
  Pcg64Random rng(5);
  for (sunindextype n : {1, 7, 13, 19}) {
    NVectorPtr x = Vector(n, true, rng), y = Vector(n, true, rng),
               w = Vector(n, true, rng, 0.1, 2.0);
    NVectorPtr id = Vector(n, true, rng), z = Vector(n, true, rng), ref = Vector(n, false, rng);
    for (double& v : Span(id.get())) v = v > 0.0 ? 1.0 : 0.0;
    auto same = [&](const char* what) {
      for (sunindextype i = 0; i < n; ++i) {
        EXPECT_EQ(Span(z.get())[i], Span(ref.get())[i]) << what << " n " << n << " i " << i;
      }
    };
    N_VLinearSum(0.3, x.get(), -1.7, y.get(), z.get());
    N_VLinearSum_Serial(0.3, x.get(), -1.7, y.get(), ref.get());
    same("linearsum");
    N_VScale(2.5, x.get(), z.get());
    N_VScale_Serial(2.5, x.get(), ref.get());
    same("scale");
    N_VProd(x.get(), y.get(), z.get());
    N_VProd_Serial(x.get(), y.get(), ref.get());
    same("prod");
    N_VDiv(x.get(), w.get(), z.get());
    N_VDiv_Serial(x.get(), w.get(), ref.get());
    same("div");
    N_VAbs(x.get(), z.get());
    N_VAbs_Serial(x.get(), ref.get());
    same("abs");
    N_VInv(w.get(), z.get());
    N_VInv_Serial(w.get(), ref.get());
    same("inv");
    N_VAddConst(x.get(), 0.25, z.get());
    N_VAddConst_Serial(x.get(), 0.25, ref.get());
    same("addconst");
    N_VConst(3.0, z.get());
    N_VConst_Serial(3.0, ref.get());
    same("const");
    N_VCompare(0.5, x.get(), z.get());
    N_VCompare_Serial(0.5, x.get(), ref.get());
    same("compare");
    EXPECT_EQ(N_VInvTest(w.get(), z.get()), N_VInvTest_Serial(w.get(), ref.get()));
    same("invtest");
    auto close = [n](double a, double b, const char* what) {
      EXPECT_NEAR(a, b, 8.0 * kEps * std::max(1.0, std::abs(b)) * static_cast<double>(n)) << what;
    };
    close(N_VDotProd(x.get(), y.get()), N_VDotProd_Serial(x.get(), y.get()), "dotprod");
    close(N_VMaxNorm(x.get()), N_VMaxNorm_Serial(x.get()), "maxnorm");
    close(N_VMin(x.get()), N_VMin_Serial(x.get()), "min");
    close(N_VWrmsNorm(x.get(), w.get()), N_VWrmsNorm_Serial(x.get(), w.get()), "wrmsnorm");
    close(N_VWrmsNormMask(x.get(), w.get(), id.get()),
          N_VWrmsNormMask_Serial(x.get(), w.get(), id.get()),
          "wrmsnormmask");
    // Fused: z = 0.5 x - 2 y + 3 z, with z among the inputs.
    N_VScale_Serial(1.0, z.get(), ref.get());
    std::array<sunrealtype, 3> c = {0.5, -2.0, 3.0};
    std::array<N_Vector, 3> xs = {x.get(), y.get(), z.get()};
    std::vector<double> expect(static_cast<std::size_t>(n));
    for (sunindextype i = 0; i < n; ++i) {
      expect[static_cast<std::size_t>(i)] =
          0.5 * Span(x.get())[i] - 2.0 * Span(y.get())[i] + 3.0 * Span(ref.get())[i];
    }
    ASSERT_EQ(N_VLinearCombination(3, c.data(), xs.data(), z.get()), 0);
    for (sunindextype i = 0; i < n; ++i)
      close(Span(z.get())[i], expect[static_cast<std::size_t>(i)], "lincomb");
    // Z_i = a_i x + Y_i with Z_0 = x itself.
    NVectorPtr x_copy = Vector(n, false, rng);
    N_VScale_Serial(1.0, x.get(), x_copy.get());
    std::array<sunrealtype, 2> a = {2.0, -1.0};
    std::array<N_Vector, 2> ys = {y.get(), w.get()}, zs = {x.get(), z.get()};
    ASSERT_EQ(N_VScaleAddMulti(2, a.data(), x.get(), ys.data(), zs.data()), 0);
    for (sunindextype i = 0; i < n; ++i) {
      EXPECT_EQ(Span(x.get())[i], 2.0 * Span(x_copy.get())[i] + Span(y.get())[i]);
      EXPECT_EQ(Span(z.get())[i], -1.0 * Span(x_copy.get())[i] + Span(w.get())[i]);
    }
    std::array<sunrealtype, 2> dots{};
    ASSERT_EQ(N_VDotProdMulti(2, y.get(), ys.data(), dots.data()), 0);
    close(dots[1], N_VDotProd_Serial(y.get(), w.get()), "dotprodmulti");
  }
}

TEST_F(SundialsExtensions, ClonesInheritTheFastOperations) {
  Pcg64Random rng(6);
  NVectorPtr v = Vector(13, true, rng);
  NVectorPtr c(N_VClone(v.get()));
  EXPECT_EQ(c->ops->nvwrmsnorm, v->ops->nvwrmsnorm);
  EXPECT_NE(c->ops->nvwrmsnorm, &N_VWrmsNorm_Serial);
  EXPECT_EQ(N_VGetLength(c.get()), 13);
}

TEST_F(SundialsExtensions, EigenDenseSolverAgreesWithSunLinSolDenseAndReportsSingularity) {
  Pcg64Random rng(7);
  constexpr sunindextype n = 13;
  SunMatrixPtr a(SUNDenseMatrix(n, n, ctx_)), a_copy(SUNDenseMatrix(n, n, ctx_));
  NVectorPtr b = Vector(n, false, rng), x = Vector(n, false, rng), x_ref = Vector(n, false, rng);
  double* d = SUNDenseMatrix_Data(a.get());
  for (sunindextype i = 0; i < n * n; ++i) d[i] = rng.Uniform() - 0.5;
  for (sunindextype i = 0; i < n; ++i) d[i + i * n] += 3.0;  // well conditioned
  SUNMatCopy(a.get(), a_copy.get());
  SunLinSolPtr eigen = MakeEigenDenseLinearSolver(ctx_, static_cast<std::size_t>(n));
  SunLinSolPtr dense(SUNLinSol_Dense(b.get(), a_copy.get(), ctx_));
  EXPECT_EQ(SUNLinSolGetType(eigen.get()), SUNLINEARSOLVER_DIRECT);
  ASSERT_EQ(SUNLinSolInitialize(eigen.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolInitialize(dense.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(eigen.get(), a.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(dense.get(), a_copy.get()), SUNLS_SUCCESS);  // factors in place
  ASSERT_EQ(SUNLinSolSolve(eigen.get(), a.get(), x.get(), b.get(), 0.0), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(dense.get(), a_copy.get(), x_ref.get(), b.get(), 0.0), SUNLS_SUCCESS);
  for (sunindextype i = 0; i < n; ++i) {
    EXPECT_NEAR(Span(x.get())[i], Span(x_ref.get())[i], 1e-13) << i;
  }
  // x and b as one vector, as IDA passes them.
  N_VScale(1.0, b.get(), x.get());
  ASSERT_EQ(SUNLinSolSolve(eigen.get(), a.get(), x.get(), x.get(), 0.0), SUNLS_SUCCESS);
  for (sunindextype i = 0; i < n; ++i) EXPECT_NEAR(Span(x.get())[i], Span(x_ref.get())[i], 1e-13);
  // A zero column: singular, a recoverable failure.
  for (sunindextype i = 0; i < n; ++i) d[i + 4 * n] = 0.0;
  EXPECT_EQ(SUNLinSolSetup(eigen.get(), a.get()), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(eigen.get()), SUNLS_LUFACT_FAIL);
}

// The block lower-triangular solver against SUNLinSol_Dense on a matrix of the x-delta layout:
// 10 unit blocks, then 2 x 2 blocks, zeros above them.
TEST_F(SundialsExtensions, BlockTriangularSolverAgreesWithSunLinSolDenseAndChecksItsStructure) {
  Pcg64Random rng(11);
  constexpr sunindextype n = 14;
  std::vector<std::size_t> blocks(10, 1);
  blocks.insert(blocks.end(), 2, 2);
  std::vector<std::size_t> block_of;
  for (std::size_t b = 0; b < blocks.size(); ++b) block_of.insert(block_of.end(), blocks[b], b);
  SunMatrixPtr a(SUNDenseMatrix(n, n, ctx_)), a_copy(SUNDenseMatrix(n, n, ctx_));
  NVectorPtr b = Vector(n, false, rng), x = Vector(n, false, rng), x_ref = Vector(n, false, rng);
  double* d = SUNDenseMatrix_Data(a.get());
  for (sunindextype k = 0; k < n; ++k) {
    for (sunindextype i = 0; i < n; ++i) {
      const bool above =
          block_of[static_cast<std::size_t>(k)] > block_of[static_cast<std::size_t>(i)];
      d[i + k * n] = above ? 0.0 : rng.Uniform() - 0.5;
    }
    d[k + k * n] += 3.0;  // well conditioned
  }
  SUNMatCopy(a.get(), a_copy.get());
  SunLinSolPtr tri = MakeBlockTriangularLinearSolver(ctx_, static_cast<std::size_t>(n), blocks);
  SunLinSolPtr dense(SUNLinSol_Dense(b.get(), a_copy.get(), ctx_));
  ASSERT_EQ(SUNLinSolInitialize(tri.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolInitialize(dense.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(tri.get(), a.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSetup(dense.get(), a_copy.get()), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(tri.get(), a.get(), x.get(), b.get(), 0.0), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(dense.get(), a_copy.get(), x_ref.get(), b.get(), 0.0), SUNLS_SUCCESS);
  for (sunindextype i = 0; i < n; ++i) {
    EXPECT_NEAR(Span(x.get())[i], Span(x_ref.get())[i], 1e-13) << i;
  }
  // x and b as one vector, as IDA passes them.
  N_VScale(1.0, b.get(), x.get());
  ASSERT_EQ(SUNLinSolSolve(tri.get(), a.get(), x.get(), x.get(), 0.0), SUNLS_SUCCESS);
  for (sunindextype i = 0; i < n; ++i) EXPECT_NEAR(Span(x.get())[i], Span(x_ref.get())[i], 1e-13);
  // A singular 2 x 2 block (its two rows equal) is a recoverable failure.
  const double saved[2] = {d[11 + 10 * n], d[11 + 11 * n]};
  d[11 + 10 * n] = d[10 + 10 * n];
  d[11 + 11 * n] = d[10 + 11 * n];
  EXPECT_EQ(SUNLinSolSetup(tri.get(), a.get()), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(tri.get()), SUNLS_LUFACT_FAIL);
  d[11 + 10 * n] = saved[0];
  d[11 + 11 * n] = saved[1];
  ASSERT_EQ(SUNLinSolSetup(tri.get(), a.get()), SUNLS_SUCCESS);
  // An entry above the blocks: not the structure promised, an unrecoverable failure.
  d[3 + 12 * n] = 1e-300;
  EXPECT_EQ(SUNLinSolSetup(tri.get(), a.get()), SUNLS_PACKAGE_FAIL_UNREC);
  EXPECT_THROW(MakeBlockTriangularLinearSolver(ctx_, 3, {1, 3}), std::invalid_argument);
  EXPECT_THROW(MakeBlockTriangularLinearSolver(ctx_, 3, {1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace pmbc::model
