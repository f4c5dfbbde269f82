// The page of `pmbc reproduce` (docs/reproduction.md): the thesis's numbers beside pmbc's, with
// 95 % intervals and verdicts, table by table (internal to reproduction*.cpp).
#pragma once

#include <string>

#include "reproduction/reproduction.hpp"
#include "reproduction/results.hpp"

namespace pmbc::reproduction::detail {

//! The Markdown page from the studies' results (`run` gives the counts and the wall time).
std::string ReproductionPage(const Results& results,
                             const ReproduceOptions& options,
                             const Reproduction& run);

}  // namespace pmbc::reproduction::detail
