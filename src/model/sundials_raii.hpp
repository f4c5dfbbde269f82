// Owning handles for the SUNDIALS objects pmbc creates, so that every one of them is freed
// on every path, early returns and exceptions included (SUNDIALS's C examples free by hand
// and leak on early returns). The pattern of sundials_base.hpp and Cantera's IdasIntegrator.
// Declare a sundials::Context before the objects created in it: members are destroyed in
// reverse order, so the context goes last.
#pragma once

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstdlib>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <sundials/sundials_context.hpp>
#include <type_traits>

namespace pmbc::model {

struct NVectorDeleter {
  void operator()(N_Vector v) const {
    if (v) N_VDestroy(v);
  }
};
struct SunMatrixDeleter {
  void operator()(SUNMatrix m) const {
    if (m) SUNMatDestroy(m);
  }
};
struct SunLinSolDeleter {
  void operator()(SUNLinearSolver s) const {
    if (s) SUNLinSolFree(s);
  }
};
struct IdaMemDeleter {
  void operator()(void* m) const {
    if (m) IDAFree(&m);
  }
};
//! IDAGetReturnFlagName returns a string from malloc that the caller frees.
struct CFreeDeleter {
  void operator()(char* p) const { std::free(p); }
};

using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using SunMatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, SunMatrixDeleter>;
using SunLinSolPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SunLinSolDeleter>;
using IdaMemPtr = std::unique_ptr<void, IdaMemDeleter>;

//! The name of an IDA return flag ("IDA_CONV_FAIL"), freed before returning.
inline std::string IdaFlagName(int flag) {
  const std::unique_ptr<char, CFreeDeleter> name(IDAGetReturnFlagName(flag));
  return name ? std::string(name.get()) : std::string("IDA flag ") + std::to_string(flag);
}

//! A SUNDIALS call that failed: the call, its flag and IDA's message.
class IdaError : public std::runtime_error {
 public:
  IdaError(const std::string& call, int flag, const std::string& message = {})
      : std::runtime_error(call + " failed: " + IdaFlagName(flag) +
                           (message.empty() ? "" : " (" + message + ")")),
        flag_(flag) {}
  int flag() const { return flag_; }

 private:
  int flag_;
};

//! Throws IdaError when `flag` < 0 (SUNDIALS's convention for errors).
inline void CheckIda(int flag, const char* call) {
  if (flag < 0) throw IdaError(call, flag);
}

//! Throws std::runtime_error when a constructor returned null.
template <typename Ptr>
Ptr CheckNew(Ptr p, const char* call) {
  if (!p) throw std::runtime_error(std::string(call) + " returned null (out of memory?)");
  return p;
}

//! A span over a serial N_Vector's data (Cantera's asSpan): the MixerDae never sees N_Vector.
inline std::span<double> Span(N_Vector v) {
  return {N_VGetArrayPointer_Serial(v), static_cast<std::size_t>(N_VGetLength_Serial(v))};
}

}  // namespace pmbc::model
