// A direct SUNLinearSolver for IDA's iteration matrix when it is block lower triangular, as the
// plant's is (mixer_dae.hpp): no balance row depends on a pH, each vessel's balance only on the
// vessels upstream, and each pH row only on its own vessel and pH. Setup inverts the diagonal
// blocks (1 x 1, or 2 x 2 for the x-delta formulation's pair), solve substitutes forward: no
// pivoting, no fill-in, the same solution as a dense LU up to rounding. [docs/engines.md 5.5]
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <cstddef>
#include <vector>

#include "model/sundials_raii.hpp"

namespace pmbc::model {

//! A new solver for n x n SUNDenseMatrix systems whose diagonal blocks, in order, have the
//! sizes `blocks` (each 1 or 2, summing to n) and whose entries above them are all zero.
//! Setup reports a singular diagonal block (a zero or non-finite pivot or determinant) as
//! SUNLS_LUFACT_FAIL (recoverable for IDA), and a non-zero entry above the blocks as
//! SUNLS_PACKAGE_FAIL_UNREC (the matrix is not of the structure promised). Owned by the
//! returned handle. Throws std::invalid_argument on bad block sizes.
SunLinSolPtr MakeBlockTriangularLinearSolver(SUNContext ctx,
                                             std::size_t n,
                                             const std::vector<std::size_t>& blocks);

}  // namespace pmbc::model
