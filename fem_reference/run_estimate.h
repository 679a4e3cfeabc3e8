// The cost of one FE tube run, estimated from its case before it runs (cases/src/run_budget.h: the
// guard rails of `straw`): the unknowns of the mesh the case asks for (the same slices as the mesh,
// fem_reference/tube/axial_slices.h), then time and memory from the measured scaling.
#pragma once

#include "fem_reference/tube_bending.h"
#include "cases/src/run_budget.h"

namespace straw::fem {

/// Unknowns of the quarter model: 3 per node of the Q_p mesh (half annulus x slices, refined).
double estimated_dofs(const TubeCase& c);
RunEstimate estimate_tube_run(const TubeCase& c);
/// `straw fem --convergence`: the h and p sequences of [fem.convergence].
RunEstimate estimate_tube_sequences(const TubeCase& c);

}  // namespace straw::fem
