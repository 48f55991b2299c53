#pragma once
// The torque-driven swing of compare-references (a free hinge on +y through
// the root of the Kane beam, tau(t) = tau0 sin(2 pi f t), no gravity) and the
// Simbody pieces the fold scenario builds on: the hinge torque, the report
// reporter and the stepping of a sampled run. The FlexiblePlate swing is also
// what IntegrationBench times. Internal to the library.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/references/DirectModel.h"
#include "flexfold/references/KaneSpinup.h"
#include "references/internal/CompareScenario.h"

#include "SimTKsimbody.h"

#include <functional>
#include <memory>

namespace flexfold {
namespace internal {

/** tau0 sin(2 pi f t) on the first mobility of a body's mobilizer. */
class HingeTorque : public SimTK::Force::Custom::Implementation {
public:
    HingeTorque(const SimTK::MobilizedBody& body, double tau0, double f)
        : body_(body), tau0_(tau0), f_(f) {}
    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    SimTK::MobilizedBody body_;
    double tau0_, f_;
};

/** The frame of a pin about y (a Pin turns about its frames' z). */
const SimTK::Rotation& pinOnY();

/** tau0 sin(2 pi f t) [N m] of t [s]. */
std::function<double(double)> sineTorque(double tau0, double f);

/** A massless body on a pin about y of `parent`, at `at` in the parent. */
SimTK::MobilizedBody::Pin addMasslessPin(SimTK::MobilizedBody& parent, const SimTK::Vec3& at);

/** A torque-driven run of the Kane beam. */
struct SwingSetup {
    KaneBeam beam;
    double tau0, f, duration, dt;    ///< [N m], [Hz], [s], report interval [s]
    double accuracy;                 ///< the direct model's
    IntegrationOptions integration;  ///< the Simbody models'
};

/** The models' integration for a FlexiblePlate run: its constraint tolerance
 * defaults to 1e-2 x the accuracy. */
IntegrationOptions withPlateConstraintTolerance(IntegrationOptions io);

/** Appends the sample of a state to a track. */
using TrackSample = std::function<void(const SimTK::State&, Track&)>;

/** Adds to `system`, before its topology is realized, the reporter that
 * samples h at the report times k dt and the end (on the states the stepper
 * interpolates there, so that reports do not cut the steps). */
void addTrackReporter(SimTK::MultibodySystem& system, const SwingSetup& w, Track& h,
                      const TrackSample& sample);

/** Steps a Simbody system from s to the end of the run, sampling h at the
 * start (the reporter of addTrackReporter samples the rest); sets the steps,
 * realizations and stepping time of h. Throws std::runtime_error when the
 * simulation ends early. */
void stepSystem(const SimTK::MultibodySystem& system, const SimTK::State& s, const SwingSetup& w,
                const IntegrationOptions& integration, const TrackSample& sample, Track& h);

/** A Kane-beam segment chain of n segments on `hub`, driven by the hinge
 * torque of w; records the tip point (L, chord/2). */
Track runSegmentChain(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                      SimTK::MobilizedBody& hub, const SwingSetup& w, int n,
                      const IntegrationOptions& integration);

/** The swing of FlexiblePlate on `model` at the fidelity and modes, at
 * w.integration (withPlateConstraintTolerance). */
Track swingFlexiblePlate(const SwingSetup& w, const std::shared_ptr<const PlateModel>& model,
                         Fidelity fidelity, int modes);
/** The swing of a chain of n rigid segments. */
Track swingSegments(const SwingSetup& w, int n, const IntegrationOptions& integration);
/** The run of a direct model from rest over w.duration at w.accuracy,
 * sampling the tip (L, chord/2) every w.dt. */
Track sampleDirect(const DirectModel& model, const SwingSetup& w);
/** The swing of the direct model (its own integrator, at w.accuracy). */
Track swingDirect(const SwingSetup& w, const std::shared_ptr<const PlateModel>& model,
                  Fidelity fidelity, int modes);

}  // namespace internal
}  // namespace flexfold
