#include "model/fast_nvector.hpp"

#include <algorithm>
#include <cmath>

namespace pmbc::model {
namespace {

inline sunrealtype* D(N_Vector v) { return NV_DATA_S(v); }
inline sunindextype N(N_Vector v) { return NV_LENGTH_S(v); }

void LinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunrealtype *xd = D(x), *yd = D(y);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void Const(sunrealtype c, N_Vector z) {
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(z); i < n; ++i) zd[i] = c;
}
void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = D(x), *yd = D(y);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}
void Div(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = D(x), *yd = D(y);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}
void Scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = D(x);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = c * xd[i];
}
void Abs(N_Vector x, N_Vector z) {
  const sunrealtype* xd = D(x);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}
void Inv(N_Vector x, N_Vector z) {
  const sunrealtype* xd = D(x);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}
void AddConst(N_Vector x, sunrealtype b, N_Vector z) {
  const sunrealtype* xd = D(x);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = xd[i] + b;
}
sunrealtype DotProd(N_Vector x, N_Vector y) {
  const sunrealtype *xd = D(x), *yd = D(y);
  sunrealtype s = 0.0;
  for (sunindextype i = 0, n = N(x); i < n; ++i) s += xd[i] * yd[i];
  return s;
}
sunrealtype MaxNorm(N_Vector x) {
  const sunrealtype* xd = D(x);
  sunrealtype m = 0.0;
  for (sunindextype i = 0, n = N(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}
sunrealtype WSqrSum(N_Vector x, N_Vector w) {
  const sunrealtype *xd = D(x), *wd = D(w);
  sunrealtype s = 0.0;
  for (sunindextype i = 0, n = N(x); i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}
sunrealtype WSqrSumMask(N_Vector x, N_Vector w, N_Vector id) {
  const sunrealtype *xd = D(x), *wd = D(w), *idd = D(id);
  sunrealtype s = 0.0;
  for (sunindextype i = 0, n = N(x); i < n; ++i) {
    if (idd[i] > 0.0) {
      const sunrealtype p = xd[i] * wd[i];
      s += p * p;
    }
  }
  return s;
}
// sqrt(sum (x_i w_i)^2 / N), the mask counting in the sum only, not in N (nvector_serial.c).
sunrealtype WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WSqrSum(x, w) / static_cast<sunrealtype>(N(x)));
}
sunrealtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(WSqrSumMask(x, w, id) / static_cast<sunrealtype>(N(x)));
}
sunrealtype Min(N_Vector x) {
  const sunrealtype* xd = D(x);
  sunrealtype m = xd[0];
  for (sunindextype i = 1, n = N(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}
void Compare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = D(x);
  sunrealtype* zd = D(z);
  for (sunindextype i = 0, n = N(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}
sunbooleantype InvTest(N_Vector x, N_Vector z) {
  const sunrealtype* xd = D(x);
  sunrealtype* zd = D(z);
  sunbooleantype no_zero = SUNTRUE;
  for (sunindextype i = 0, n = N(x); i < n; ++i) {
    if (xd[i] == 0.0) {
      no_zero = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return no_zero;
}
// z = sum_i c_i X_i. Element by element, every X_i[j] is read before z[j] is written, so z
// may be any of the X_i.
int LinearCombination(int nvec, sunrealtype* c, N_Vector* xs, N_Vector z) {
  sunrealtype* zd = D(z);
  const sunindextype n = N(z);
  for (sunindextype j = 0; j < n; ++j) {
    sunrealtype s = 0.0;
    for (int i = 0; i < nvec; ++i) s += c[i] * D(xs[i])[j];
    zd[j] = s;
  }
  return 0;
}
// Z_i = a_i x + Y_i; x[j] is read once before any Z_i[j] is written (Z_i may be x).
int ScaleAddMulti(int nvec, sunrealtype* a, N_Vector x, N_Vector* ys, N_Vector* zs) {
  const sunrealtype* xd = D(x);
  const sunindextype n = N(x);
  for (sunindextype j = 0; j < n; ++j) {
    const sunrealtype xj = xd[j];
    for (int i = 0; i < nvec; ++i) D(zs[i])[j] = a[i] * xj + D(ys[i])[j];
  }
  return 0;
}
int DotProdMulti(int nvec, N_Vector x, N_Vector* ys, sunrealtype* dots) {
  for (int i = 0; i < nvec; ++i) dots[i] = DotProd(x, ys[i]);
  return 0;
}
sunbooleantype InvTestLocal(N_Vector x, N_Vector z) { return InvTest(x, z); }

}  // namespace

void UseFastSerialOps(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = &LinearSum;
  o->nvconst = &Const;
  o->nvprod = &Prod;
  o->nvdiv = &Div;
  o->nvscale = &Scale;
  o->nvabs = &Abs;
  o->nvinv = &Inv;
  o->nvaddconst = &AddConst;
  o->nvdotprod = &DotProd;
  o->nvmaxnorm = &MaxNorm;
  o->nvwrmsnorm = &WrmsNorm;
  o->nvwrmsnormmask = &WrmsNormMask;
  o->nvmin = &Min;
  o->nvcompare = &Compare;
  o->nvinvtest = &InvTest;
  o->nvlinearcombination = &LinearCombination;
  o->nvscaleaddmulti = &ScaleAddMulti;
  o->nvdotprodmulti = &DotProdMulti;
  o->nvdotprodlocal = &DotProd;
  o->nvmaxnormlocal = &MaxNorm;
  o->nvminlocal = &Min;
  o->nvinvtestlocal = &InvTestLocal;
  o->nvwsqrsumlocal = &WSqrSum;
  o->nvwsqrsummasklocal = &WSqrSumMask;
}

}  // namespace pmbc::model
