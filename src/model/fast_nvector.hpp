// Project-built replacements for the arithmetic of SUNDIALS's serial N_Vector.
//
// Debian's SUNDIALS 6.4.1 package is built without optimisation: one N_VWrmsNorm of 13
// doubles takes about 110 ns and one N_VLinearSum about 37 ns, and IDA calls dozens of them
// per step, so on this platform they cost more than the plant's residual and Jacobian
// together (docs/engines.md section 5). UseFastSerialOps points a serial vector's operations
// at loops compiled with pmbc's flags; the vector stays an ordinary serial N_Vector (same
// content, same clone and destroy), and vectors cloned from it (all of IDA's and the linear
// solver's work vectors) inherit the operations. Every replaced operation computes what
// nvector_serial.c documents; sums may round in a different order.
#pragma once

#include <nvector/nvector_serial.h>

namespace pmbc::model {

//! Replaces the arithmetic operations of the serial N_Vector `v` (and of its future clones)
//! by pmbc's: linear sums, scalings, products, norms, comparisons and the fused
//! linear-combination, scale-add-multi and dot-product-multi operations.
void UseFastSerialOps(N_Vector v);

}  // namespace pmbc::model
