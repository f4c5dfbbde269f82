// A dense direct SUNLinearSolver that factors IDA's iteration matrix with Eigen's partial-pivot
// LU, compiled with the project's flags. SUNDIALS's own SUNLinSol_Dense does the same work;
// this one exists for speed on platforms whose SUNDIALS is built unoptimised (Debian's 6.4.1
// package spends a quarter of an ida replay in its dense LU: docs/engines.md section 5).
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <cstddef>

#include "model/sundials_raii.hpp"

namespace pmbc::model {

//! A new solver for n x n SUNDenseMatrix systems: setup factors the matrix (PA = LU), solve
//! back-substitutes. A singular factor (a zero pivot) is reported as SUNLS_LUFACT_FAIL,
//! which IDA treats as recoverable. Owned by the returned handle (SUNLinSolFree frees it).
//! Throws std::runtime_error when out of memory.
SunLinSolPtr MakeEigenDenseLinearSolver(SUNContext ctx, std::size_t n);

}  // namespace pmbc::model
