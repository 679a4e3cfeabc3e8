// The one parallel loop of the tree (studies, sweeps, the paper's tables): independent items on a
// few threads.  Every item writes only its own result slot, so what a loop computes does not
// depend on the number of threads or on which thread ran which item (bitwise identical for any
// count); threads only change when an item runs.  The DEM's per-step bond update has its own
// fixed two-way split (dem/system.h StepWorker): a loop started every time step must not start threads.
#pragma once

#include <cstddef>
#include <functional>

namespace straw {

/// Calls body(i) for i in [0, n) on `threads` threads (the calling thread is one of them); items are
/// handed out in increasing order.  The first exception an item throws stops handing out further
/// items and is rethrown here once every running item has returned.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

}  // namespace straw
