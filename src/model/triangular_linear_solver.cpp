#include "model/triangular_linear_solver.hpp"

#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace pmbc::model {
namespace {

struct Content {
  std::size_t n = 0;
  std::vector<std::size_t> start;  // first row of each block, and n at the end
  // The non-zero entries left of the diagonal blocks, row by row: entry e is A(row[e], col[e])
  // = value[e]; those of block b are first[b] .. first[b + 1] - 1.
  std::vector<std::size_t> row, col, first;
  std::vector<double> value;
  std::vector<std::array<double, 4>> inverse;  // each block's inverse, column-major
  long last_flag = SUNLS_SUCCESS;
};

Content* Get(SUNLinearSolver s) { return static_cast<Content*>(s->content); }

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int Initialize(SUNLinearSolver s) {
  Get(s)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

// Called from C: nothing here throws (the buffers are sized at construction).
int Setup(SUNLinearSolver s, SUNMatrix m) {
  Content* c = Get(s);
  const std::size_t n = c->n;
  const double* a = SUNDenseMatrix_Data(m);
  std::size_t e = 0;
  for (std::size_t b = 0; b + 1 < c->start.size(); ++b) {
    const std::size_t s0 = c->start[b], s1 = c->start[b + 1];
    c->first[b] = e;
    for (std::size_t i = s0; i < s1; ++i) {  // capacity n (n - 1) / 2 + n: never reallocates
      for (std::size_t k = 0; k < s0; ++k) {
        const double v = a[i + k * n];
        if (v == 0.0) continue;
        c->row[e] = i;
        c->col[e] = k;
        c->value[e] = v;
        ++e;
      }
    }
    for (std::size_t k = s1; k < n; ++k) {  // above the block: must be zero
      for (std::size_t i = s0; i < s1; ++i) {
        if (a[i + k * n] != 0.0) {
          c->last_flag = SUNLS_PACKAGE_FAIL_UNREC;
          return SUNLS_PACKAGE_FAIL_UNREC;
        }
      }
    }
    std::array<double, 4>& inv = c->inverse[b];
    if (s1 - s0 == 1) {
      const double d = a[s0 + s0 * n];
      if (!(d != 0.0) || !std::isfinite(d)) {
        c->last_flag = SUNLS_LUFACT_FAIL;
        return SUNLS_LUFACT_FAIL;
      }
      inv[0] = 1.0 / d;
    } else {
      const double p = a[s0 + s0 * n], q = a[s0 + 1 + s0 * n];              // (0,0), (1,0)
      const double r = a[s0 + (s0 + 1) * n], t = a[s0 + 1 + (s0 + 1) * n];  // (0,1), (1,1)
      const double det = p * t - r * q;
      if (!(det != 0.0) || !std::isfinite(det)) {
        c->last_flag = SUNLS_LUFACT_FAIL;
        return SUNLS_LUFACT_FAIL;
      }
      inv = {t / det, -q / det, -r / det, p / det};
    }
  }
  c->first.back() = e;
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

// x and b may be one vector: each block reads its rows of b before writing its rows of x, and
// only the rows of x above it, already solved.
int Solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  Content* c = Get(s);
  double* xv = N_VGetArrayPointer(x);
  const double* bv = N_VGetArrayPointer(b);
  for (std::size_t blk = 0; blk + 1 < c->start.size(); ++blk) {
    const std::size_t s0 = c->start[blk], s1 = c->start[blk + 1];
    std::array<double, 2> rhs{bv[s0], s1 - s0 == 2 ? bv[s0 + 1] : 0.0};
    for (std::size_t e = c->first[blk]; e < c->first[blk + 1]; ++e) {
      rhs[c->row[e] - s0] -= c->value[e] * xv[c->col[e]];
    }
    const std::array<double, 4>& inv = c->inverse[blk];
    if (s1 - s0 == 1) {
      xv[s0] = inv[0] * rhs[0];
    } else {
      xv[s0] = inv[0] * rhs[0] + inv[2] * rhs[1];
      xv[s0 + 1] = inv[1] * rhs[0] + inv[3] * rhs[1];
    }
  }
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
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

SunLinSolPtr MakeBlockTriangularLinearSolver(SUNContext ctx,
                                             std::size_t n,
                                             const std::vector<std::size_t>& blocks) {
  auto content = std::make_unique<Content>();
  content->n = n;
  std::size_t sum = 0;
  content->start.push_back(0);
  for (std::size_t m : blocks) {
    if (m != 1 && m != 2) {
      throw std::invalid_argument("MakeBlockTriangularLinearSolver: blocks must be 1 or 2 wide");
    }
    sum += m;
    content->start.push_back(sum);
  }
  if (sum != n || n == 0) {
    throw std::invalid_argument("MakeBlockTriangularLinearSolver: the blocks must sum to n > 0");
  }
  const std::size_t capacity = n * (n + 1) / 2;
  content->row.assign(capacity, 0);
  content->col.assign(capacity, 0);
  content->value.assign(capacity, 0.0);
  content->first.assign(blocks.size() + 1, 0);
  content->inverse.assign(blocks.size(), std::array<double, 4>{});
  SunLinSolPtr s(CheckNew(SUNLinSolNewEmpty(ctx), "SUNLinSolNewEmpty"));
  s->ops->gettype = &GetType;
  s->ops->getid = &GetId;
  s->ops->initialize = &Initialize;
  s->ops->setup = &Setup;
  s->ops->solve = &Solve;
  s->ops->lastflag = &LastFlag;
  s->ops->free = &Free;
  s->content = content.release();  // freed by Free, through the handle's SUNLinSolFree
  return s;
}

}  // namespace pmbc::model
