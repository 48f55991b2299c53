#pragma once
// The "fold" scenario of compare-references (FoldComparison.cpp): its setup
// from the options and its FoldingWing run, shared with the benchmark set
// (bench/BenchmarkSetBench.cpp). Internal to the library.
#include "flexfold/references/CompareReferences.h"
#include "flexfold/wing/FoldingWing.h"
#include "references/internal/CompareScenario.h"
#include "references/internal/SwingRun.h"

#include <memory>

namespace flexfold {
namespace internal {

/** The two-hinge wing of the fold scenario. */
struct FoldSetup {
    SwingSetup run;      ///< the Kane beam, τ0, f, duration, report interval, integration
    RigidPanel inner;    ///< beam-like inner panel
    AngleSchedule root;  ///< θ1(t)
};

/** The fold of compare-references' options o on `beam`. */
FoldSetup makeFoldSetup(const CompareReferencesOptions& o, const KaneBeam& beam);

/** The FoldingWing run of w (the outer plate `model` at the fidelity and
 * modes), integrated at w.run.integration (withPlateConstraintTolerance);
 * records the tip deflection in F and the tip location in Ground. */
Track foldWing(const FoldSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
               int modes);

}  // namespace internal
}  // namespace flexfold
