// Phase 2's quality optimisation (internal, not part of the public API), run by
// remove_small_angles() after the repair on the same local editor (its error-bound samples have
// followed every repair): sweeps of flips and relocations that raise the summed triangle quality Q,
// then a worst-first pass that lifts the poorest faces, then the smallest Q lifted while it can be.
// No move adds a bad triangle.
#pragma once

#include "remeshing/defaults.h"
#include "remeshing/local_editing.h"

namespace lwr {

struct QualityOptimizationOptions {
    //! Sweeps of flips and relocations raising the summed Q, stopping at the first one without a
    //! move; 0 -> none (and no worst-first pass either).
    int sweeps = kDefaultQualitySweeps;
    //! The surface stays within this fraction of max_error: the rest is margin for what lies
    //! between the samples (the sampled Hausdorff distance sees more).
    double error_fraction = 0.7;
    //! The worst-first pass skips a face whose lift failed while nothing within two rings of its
    //! corners moved since (the same lift would fail again); false tries every face every round
    //! (the same result, for tests).
    bool skip_unchanged = true;
};

struct QualityOptimizationReport {
    int sweep_moves = 0;    //!< flips and relocations of the summed-Q sweeps and the polish
    int worst_moves = 0;    //!< those of the worst-first pass and of the lift of the smallest Q
    int worst_skipped = 0;  //!< the worst-first pass's faces not tried again (see skip_unchanged)
    double seconds = 0;
};

//! Flips and relocations that raise the triangle quality Q, each kept only when every new face
//! has its angles within [theta, max_angle] of \p editor and the error stays within
//! options.error_fraction of the bound: first up to options.sweeps sweeps raising the summed Q of
//! the faces a move replaces, then a worst-first pass raising the smallest (not lowering the sum),
//! then the smallest Q of all raised by relocations that may give a little of the sum, which
//! sweeps keeping that Q_min win back, and last a polish of the summed Q by a compass search at
//! each vertex that lowers no ring's smallest Q or smallest angle.
//! \pre 0 <= options.sweeps and 0 < options.error_fraction <= 1
QualityOptimizationReport optimize_quality(LocalEditor& editor, const QualityOptimizationOptions& options = {});

}  // namespace lwr
