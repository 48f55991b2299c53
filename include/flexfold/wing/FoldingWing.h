#pragma once
/** @file
 * FoldingWing: a hinge chain of rigid inner panels carrying a flexible outer
 * plate (FlexiblePlate) on a fold hinge, built inside any Simbody system on
 * any parent MobilizedBody (Ground, or a fuselage body).
 *
 * Frames (docs/notation.md). W is the wing's root frame, fixed on the parent P
 * at X_PW (given by the user). Every panel k has its own frame P_k with the
 * plate convention: origin at the panel's root leading edge, on its hinge
 * line; x spanwise, y along the hinge line (from the leading edge towards the
 * trailing edge), z normal. Hinge k is a revolute joint about the common y
 * axis of its two sides:
 *   hinge 0 (the root hinge, angle θ1): W → P_0, at W's origin;
 *   hinge k (k ≥ 1):                     P_(k−1) → P_k, at the tip leading
 *                                        edge of panel k−1, (a, y_LE(a), 0);
 * the last hinge (the fold hinge, θ2 for the paper's two-plate wing) carries
 * the flexible outer plate, whose floating frame F = P_last. With all angles
 * zero the panels lie flat in W's x-y plane. X_(P_(k−1) P_k)(θ) = translation
 * to the hinge point, then rotation by θ about +y (right hand): a positive
 * angle moves a panel's tip towards −z of the panel inboard of it.
 *
 * Rigid panels are thin laminae of areal density ρh over their quadrilateral
 * planform: mass m = ρh A, centre of mass and inertia from the closed form
 * of the polygon (I_zz = I_xx + I_yy, as for the plate's rigid lamina), and
 * they are drawn as slabs of their real thickness (DecorativeMesh).
 *
 * Actuation per hinge (HingeActuation): free (optionally an applied torque
 * τ(t)), locked (a Weld at a fixed angle), prescribed (a Motion::Custom that
 * follows an AngleSchedule exactly: θ, θ̇ and θ̈), or a servo
 * τ = −k (θ − θc(t)) − c (θ̇ − θ̇c(t)) (+ τ(t)); any free or servo hinge may
 * have stops (Force::MobilityLinearStop). The servo is an actuator (it does
 * work; it reports no potential energy), so that the energy balance is
 * E(t) − E(0) = ∫ Σ τ_k θ̇_k dt − (damping losses), with E from
 * System::calcEnergy.
 *
 * Units: SI, angles in radians. Throws std::invalid_argument for bad input
 * (the message names the value and the allowed range).
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/element/PlateModel.h"

#include "SimTKsimbody.h"

#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** A smooth angle schedule through waypoints (t_k, θ_k): constant θ_0 before
 * t_0 and θ_last after the last time; between two waypoints a transition
 * θ = θ_k + (θ_(k+1) − θ_k) s(τ), τ = (t − t_k)/(t_(k+1) − t_k), with
 *   Quintic: s = 10τ³ − 15τ⁴ + 6τ⁵ (zero rate and acceleration at both ends);
 *   Cosine:  s = (1 − cos πτ)/2 (zero rate at the ends; the acceleration
 *            jumps there).
 * Angle, rate and acceleration are exact derivatives of one another. */
class AngleSchedule {
public:
    enum class Profile { Quintic, Cosine };

    /** Constant 0. */
    AngleSchedule();
    /** Constant angle [rad]. */
    static AngleSchedule constant(double angle_rad);
    /** Waypoints: times strictly increasing [s], as many angles [rad], at least
     * one of each, all finite. Throws std::invalid_argument otherwise. */
    AngleSchedule(std::vector<double> times_s, std::vector<double> angles_rad,
                  Profile profile = Profile::Quintic);

    double getAngle(double t) const;         ///< θ(t) [rad]
    double getRate(double t) const;          ///< θ̇(t) [rad/s]
    double getAcceleration(double t) const;  ///< θ̈(t) [rad/s²]
    double getMinAngle() const;
    double getMaxAngle() const;
    const std::vector<double>& getTimes() const { return times_; }
    const std::vector<double>& getAngles() const { return angles_; }
    Profile getProfile() const { return profile_; }

private:
    /** Segment index and τ; returns false outside the waypoints (constant). */
    void eval(double t, double& q, double& qd, double& qdd) const;
    std::vector<double> times_, angles_;
    Profile profile_ = Profile::Quintic;
};

/** "quintic", "cosine" (the file spelling); fromString throws
 * std::invalid_argument for any other name. */
const char* toString(AngleSchedule::Profile p);
AngleSchedule::Profile angleProfileFromString(const std::string& name);
std::vector<std::string> angleProfileNames();

/** How one hinge is driven. */
struct HingeActuation {
    enum class Mode {
        Free,        ///< free to rotate; `torque` (if set) applied
        Locked,      ///< welded at `lockedAngle_rad` (no coordinate)
        Prescribed,  ///< θ(t) = schedule (Motion::Custom)
        Servo        ///< τ = −k(θ − θc) − c(θ̇ − θ̇c) + torque(t), θc = schedule
    };
    Mode mode = Mode::Free;
    AngleSchedule schedule;             ///< Prescribed: θ(t); Servo: θc(t)
    double lockedAngle_rad = 0;         ///< Locked
    double servoStiffness_N_m_rad = 0;  ///< Servo: k > 0 [N m/rad]
    double servoDamping_N_m_s_rad = 0;  ///< Servo: c ≥ 0 [N m s/rad]
    TimeFunction torque;  ///< extra applied torque τ(t) [N m] (Free, Servo), empty = none
    /** Stops: on a Free or Servo hinge a MobilityLinearStop at [lower, upper]
     * with the given stiffness [N m/rad] and Hunt-Crossley dissipation
     * [s/rad]; on a Prescribed or Locked hinge only a check that the schedule
     * (or the locked angle) stays within [lower, upper]. */
    bool hasStops = false;
    double lowerStop_rad = -SimTK::Pi, upperStop_rad = SimTK::Pi;
    double stopStiffness_N_m_rad = 1e3;
    double stopDissipation_s_rad = 1.0;
    /** Initial angle and rate of a Free hinge (a Servo starts at θc(0), θ̇c(0)). */
    double initialAngle_rad = 0, initialRate_rad_s = 0;

    static HingeActuation free(TimeFunction torque = TimeFunction());
    static HingeActuation locked(double angle_rad);
    static HingeActuation prescribed(const AngleSchedule& schedule);
    static HingeActuation servo(const AngleSchedule& command, double stiffness_N_m_rad,
                                double damping_N_m_s_rad);
    /** Throws std::invalid_argument naming the bad field (`what` prefixes the
     * message, e.g. "hinge 1"). */
    void validate(const std::string& what) const;
};

/** "free", "locked", "prescribed", "servo" (the file spelling). */
const char* toString(HingeActuation::Mode m);
HingeActuation::Mode hingeModeFromString(const std::string& name);
std::vector<std::string> hingeModeNames();

/** A rigid panel: planform (in its own frame P_k, plate convention) and the
 * lamina's thickness [m] and density [kg/m³]. */
struct RigidPanel {
    Planform planform;
    double thickness_m = 0.002;
    double density_kg_m3 = 1600;
    /** Throws std::invalid_argument (planform, or non-positive h or ρ). */
    void validate() const;
    /** Lamina mass properties about P_k's origin, in P_k (closed form). */
    SimTK::MassProperties calcMassProperties() const;
};

/** Geometry of a folding wing: the rigid inner panels (root to tip; the
 * paper's wing has one) and the flexible outer plate. */
struct FoldingWingGeometry {
    std::vector<RigidPanel> innerPanels;
    std::shared_ptr<const PlateModel> outerPlate;
    /** Checks every panel, the plate, and that each panel's root chord is the
     * previous panel's tip chord (to 1e-6 relative): the panels meet along
     * their whole hinge line. Throws std::invalid_argument. */
    void validate() const;
};

struct FoldingWingOptions {
    FlexiblePlateOptions plate;
    /** One per hinge (root first); empty = all Free. */
    std::vector<HingeActuation> hinges;
    bool decorate = true;                      ///< panel slabs and hinge axes
    SimTK::Vec3 panelColor{0.62, 0.66, 0.72};  ///< RGB of the rigid panels
    SimTK::Vec3 hingeColor{0.85, 0.55, 0.15};  ///< RGB of the hinge axes
};

class FoldingWing {
public:
    /** Builds the wing on `parent` with its root frame W at X_PW. The hinges
     * are numbered from the root: 0 .. getNumHinges() − 1 (the last is the
     * fold hinge of the flexible plate). Throws std::invalid_argument for
     * invalid geometry, a hinge count that does not match, or bad actuation.
     * Call before the system's realizeTopology(). */
    FoldingWing(SimTK::GeneralForceSubsystem& forces, SimTK::MobilizedBody& parent,
                const SimTK::Transform& X_PW, const FoldingWingGeometry& geometry,
                const FoldingWingOptions& options = FoldingWingOptions());

    int getNumHinges() const;
    int getNumRigidPanels() const;
    const FoldingWingGeometry& getGeometry() const;
    const FlexiblePlate& getOuterPlate() const;
    FlexiblePlate& updOuterPlate();
    const HingeActuation& getHingeActuation(int hinge) const;
    /** The body outboard of hinge k: rigid panel k, or the plate's frame F
     * for the last hinge. */
    const SimTK::MobilizedBody& getHingeBody(int hinge) const;
    /** Hinge line of hinge k on its inboard body: origin and y axis (the
     * joint axis) of the hinge frame, in that body (W on the parent for k = 0). */
    SimTK::Transform getHingeFrameOnInboardBody(int hinge) const;

    // ---------------------------------------------------------- state ----
    /** Sets the initial angles and rates of Free and Servo hinges (the
     * state at Stage::Model or later) and calls system.prescribe() so that
     * prescribed hinges are on their schedule. */
    void setInitialState(SimTK::State& state) const;
    double getHingeAngle(const SimTK::State& state, int hinge) const;  ///< [rad]
    double getHingeRate(const SimTK::State& state, int hinge) const;   ///< [rad/s]
    /** Torque the hinge's actuation applies [N m]: the applied torque plus the
     * servo (Free/Servo, Stage::Velocity), or the torque the Motion applies
     * (Prescribed, Stage::Acceleration; MobilizedBody::getOneTau). Stops are
     * not included. 0 for a Locked hinge. */
    double calcHingeTorque(const SimTK::State& state, int hinge) const;
    /** Σ_k τ_k θ̇_k [W] (Stage::Acceleration if any hinge is prescribed). */
    double calcActuatorPower(const SimTK::State& state) const;

    // ------------------------------------------------------ the tip ----
    /** Mid-chord point of the outer plate's tip edge, (x, y) in F [m]. */
    SimTK::Vec2 getTipPoint() const;
    /** Transverse deflection w at the tip point [m] (in F, along z_F). */
    double calcTipDeflection(const SimTK::State& state) const;
    /** Deformed tip point in Ground [m]. */
    SimTK::Vec3 findTipLocationInGround(const SimTK::State& state) const;

    /** The free and servo hinges as coordinates for linearize(). */
    std::vector<RigidCoordinate> getHingeCoordinates() const;

private:
    struct Impl;
    std::shared_ptr<Impl> impl_;
};

}  // namespace flexfold
