// The cost of one DEM bending run, estimated from its case before it runs (cases/src/run_budget.h:
// the guard rails of `straw`).  Builds the straw (the setup, ~0.01 s for the paper's) to know its
// bonds, interfaces and time step; runs nothing.
#pragma once

#include "dem/bending_run.h"
#include "cases/src/run_budget.h"

namespace straw::dem {

/// `writes_output`: the run writes its files (`straw dem --out`), ParaView snapshots included.
RunEstimate estimate_dem_run(const DemBendingCase& c, bool writes_output = false);

}  // namespace straw::dem
