#include "model/eigen_linear_solver.hpp"

#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <new>
#include <stdexcept>

namespace pmbc::model {
namespace {

struct Content {
  explicit Content(std::size_t n)
      : lu(static_cast<Eigen::Index>(n)),
        rhs(static_cast<Eigen::Index>(n)),
        last_flag(SUNLS_SUCCESS),
        size(n) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd rhs;  // b copied, as IDA may pass x and b as one vector
  long last_flag;
  std::size_t size;
};

Content* Get(SUNLinearSolver s) { return static_cast<Content*>(s->content); }

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int Initialize(SUNLinearSolver s) {
  Get(s)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

// These are called from C: no exception may leave them.
int Setup(SUNLinearSolver s, SUNMatrix a) {
  Content* c = Get(s);
  try {
    const auto n = static_cast<Eigen::Index>(c->size);
    // SUNDenseMatrix stores its columns contiguously (column-major), as Eigen does.
    const Eigen::Map<const Eigen::MatrixXd> m(SUNDenseMatrix_Data(a), n, n);
    c->lu.compute(m);
    const auto d = c->lu.matrixLU().diagonal();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(d[i] != 0.0)) {  // zero (or NaN) pivot: singular
        c->last_flag = SUNLS_LUFACT_FAIL;
        return SUNLS_LUFACT_FAIL;
      }
    }
    c->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
  } catch (...) {
    c->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
}

int Solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  Content* c = Get(s);
  try {
    const auto n = static_cast<Eigen::Index>(c->size);
    Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), n);
    const Eigen::Map<const Eigen::VectorXd> bv(N_VGetArrayPointer(b), n);
    c->rhs = bv;
    xv = c->lu.solve(c->rhs);
    c->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
  } catch (...) {
    c->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
}

sunindextype LastFlag(SUNLinearSolver s) { return Get(s)->last_flag; }

int Free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete Get(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SunLinSolPtr MakeEigenDenseLinearSolver(SUNContext ctx, std::size_t n) {
  SunLinSolPtr s(CheckNew(SUNLinSolNewEmpty(ctx), "SUNLinSolNewEmpty"));
  s->ops->gettype = &GetType;
  s->ops->getid = &GetId;
  s->ops->initialize = &Initialize;
  s->ops->setup = &Setup;
  s->ops->solve = &Solve;
  s->ops->lastflag = &LastFlag;
  s->ops->free = &Free;
  s->content = new Content(n);  // freed by Free, through the handle's SUNLinSolFree
  return s;
}

}  // namespace pmbc::model
