#pragma once
/** @file
 * FlexiblePlate: an assumed-mode flexible plate attached to any Simbody
 * MobilizedBody B at a frame F fixed on it (X_BF, identity by default: the
 * plate's floating frame), built from ordinary Simbody parts.
 *
 * The plate's kinetic energy T = ½ ∫ m |v + ω×(r + U + w e_z) + U̇ + ẇ e_z|² dA
 * (w = Σ φ_j η_j, U the second-order foreshortening) is reproduced by the
 * equivalent mechanism of EquivalentMechanism.h: a rigid remainder lamina
 * welded to B at X_BF (its body frame is F) plus N point-mass carriers
 * mobilized on the lamina, exactly to second order in η.
 *
 * Plate frame F (docs/notation.md): origin at the root leading edge, x along
 * the span, y along the root chord (aft), z the plate normal; the planform
 * lies in F's x-y plane. The plate adds generalized coordinates (its
 * carriers' q and u) to the System: see getNumQ() and getQIndices().
 *
 *  - Fidelity::Rigid: the whole plate (with its carried bodies) is one
 *    rigid body welded to F.
 *  - Fidelity::Linear: carriers on Slider mobilizers along F's z (ζ = S η),
 *    bending stiffness ½ ηᵀ K η, no foreshortening (the paper's "linear").
 *  - Fidelity::Nonlinear: carriers on Translation mobilizers and a custom
 *    holonomic constraint holding their in-plane coordinates at d_k(η)
 *    (the paper's "rigid-flexible coupling" model).
 *
 * The elastic force (Force::Custom: stiffness, modal damping, potential
 * energy) and the foreshortening constraint (Constraint::Custom) are the
 * project's custom Simbody elements. The plate never owns the System.
 * Units: SI. Plate points are given by their undeformed position (x, y) in
 * F [m]. See docs/theory.md and docs/notation.md.
 */
#include "flexfold/element/EquivalentMechanism.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/element/PlatePointLoad.h"

#include "SimTKsimbody.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** The most Ritz modes one FlexiblePlate retains (its hot paths use
 * fixed-size buffers of this length). */
constexpr int kMaxPlateModes = 64;

enum class Fidelity { Rigid, Linear, Nonlinear };

/** "rigid", "linear", "nonlinear" (throws std::invalid_argument otherwise). */
Fidelity fidelityFromString(const std::string& name);
const char* toString(Fidelity f);

struct FlexiblePlateOptions {
    Fidelity fidelity = Fidelity::Nonlinear;
    /** Ritz modes retained: 1..min(PlateModel::getNumModes(), kMaxPlateModes)
     * in linear and nonlinear fidelity. The rigid fidelity retains none (its
     * getNumModes() is 0) and accepts any count from 0 to that maximum, so that
     * one set of options serves every fidelity. The nonlinear fidelity needs at least 3
     * for a plate: its foreshortening constraint holds three carriers that
     * must span a triangle (the constructor refuses fewer with a message
     * saying so; a beam-like basis, whose collinear carriers reproduce the
     * foreshortening moments, may do with fewer). The Kane spin-up converges
     * to 0.1 % with 3 modes (docs/spin-studies.md); retain the modes whose
     * frequencies the motion reaches. Explicit integrators run at the
     * stability limit of the highest retained mode: use accuracy 1e-6 or
     * tighter (looser is not cheaper; docs/composing.md, section 5). When the
     * highest retained mode is more than 100 times the first, the plate
     * records a warning naming it and the explicit step it forces
     * (FlexiblePlate::getWarnings()). */
    int numModes = 6;
    /** Modal damping ratio per Ritz mode (one value for all, or one per
     * mode, or empty for none); each in [0, 10). Must be empty in rigid
     * fidelity (no modes: refused rather than ignored). */
    std::vector<double> dampingRatio;
    /** Nonlinear fidelity with a membrane-model plate only: add the quartic
     * membrane energy V4(η) (stretching the foreshortened surface cannot
     * avoid, e.g. in twist) to the elastic force element, with its exact
     * gradient. Throws std::invalid_argument otherwise. */
    bool membraneEnergy = false;
};

namespace internal {
struct PlateData;
struct PlateDataAccess;  // the point supports and frames (PlatePointSupport.h, PlatePointFrame.h)
}

/** A time function f(t) [unit of the load] used by the plate loads. */
using TimeFunction = std::function<double(double)>;

class FlexiblePlate {
public:
    /** Attaches the plate to `body` B with its plate frame F at X_BF on B
     * (the transform of F in B's body frame). Throws std::invalid_argument
     * for a non-finite or non-orthonormal X_BF, bad options (numModes out of
     * range, the body belonging to another System than forces) and when the
     * nonlinear mechanism cannot be built (see EquivalentMechanism::build);
     * std::logic_error once the System's topology has been realized (make
     * every plate before realizeTopology()). */
    FlexiblePlate(SimTK::GeneralForceSubsystem& forces, SimTK::MobilizedBody& body,
                  const SimTK::Transform& X_BF, std::shared_ptr<const PlateModel> model,
                  const FlexiblePlateOptions& options = FlexiblePlateOptions());
    /** Same, with F = B's body frame (X_BF = identity). */
    FlexiblePlate(SimTK::GeneralForceSubsystem& forces, SimTK::MobilizedBody& body,
                  std::shared_ptr<const PlateModel> model,
                  const FlexiblePlateOptions& options = FlexiblePlateOptions());

    Fidelity getFidelity() const;
    /** The modes the plate retains: options.numModes in linear and
     * nonlinear fidelity, 0 in rigid fidelity. */
    int getNumModes() const;
    /** What construction found questionable but allowed, one sentence each
     * (today: a top retained mode far above the first, with the explicit step
     * it forces). Empty when nothing was found. */
    const std::vector<std::string>& getWarnings() const;
    const PlateModel& getPlateModel() const;
    const EquivalentMechanism& getMechanism() const;
    /** The host MobilizedBody B the plate was attached to. */
    const SimTK::MobilizedBody& getBody() const;
    /** X_BF: the plate frame F in B's body frame. */
    const SimTK::Transform& getFrameOnBody() const;
    /** The MobilizedBody whose body frame is the plate frame F: the lamina,
     * welded to B at X_BF (so getFrame().getBodyTransform(s) is X_GF). */
    const SimTK::MobilizedBody& getFrame() const;
    /** The carrier bodies (empty in rigid fidelity), children of the lamina. */
    const std::vector<SimTK::MobilizedBodyIndex>& getCarrierBodies() const;
    /** The rigid lamina welded to B at X_BF (the remainder, or the whole plate). */
    SimTK::MobilizedBodyIndex getLaminaBody() const;

    // ---------------------------------------------------- coordinates ----
    /** The plate's own generalized coordinates. State::getNQ() and getNU()
     * count them with the host model's: n carrier coordinates in linear
     * fidelity, n + 6 in nonlinear (three carriers move in the plane too,
     * held by the foreshortening constraint), none in rigid fidelity. They
     * are contiguous (q and u have the same count; q̇ = u) and are set
     * consistently only through setModalAmplitudes / setModalRates /
     * setUndeformed: a loop that sets every q of a System (for example to
     * random values) must skip those for which ownsQ() is true, or reset the
     * plate afterwards. The index queries (getFirstQIndex ... ownsU) need the
     * State realized to Model and throw std::logic_error otherwise, in every
     * fidelity. */
    int getNumQ() const;
    int getNumU() const;
    /** First q (u) index of the plate's coordinates; invalid if it has none. */
    SimTK::QIndex getFirstQIndex(const SimTK::State& state) const;
    SimTK::UIndex getFirstUIndex(const SimTK::State& state) const;
    std::vector<SimTK::QIndex> getQIndices(const SimTK::State& state) const;
    std::vector<SimTK::UIndex> getUIndices(const SimTK::State& state) const;
    /** True when q (u) is one of this plate's coordinates. */
    bool ownsQ(const SimTK::State& state, SimTK::QIndex q) const;
    bool ownsU(const SimTK::State& state, SimTK::UIndex u) const;
    /** Sets the plate to rest, undeformed: η = 0, η̇ = 0 (all its q and u). */
    void setUndeformed(SimTK::State& state) const;

    // ---------------------------------------------------------- loads ----
    /** Generalized force Q(t) on Ritz mode `mode` (0-based): virtual work
     * Q δη_mode, so Q is in N kg^-½ (η in m kg^½, mass-normalised modes).
     * Call before realizeTopology (after it, std::logic_error at the call).
     * In rigid fidelity the plate has no modes and the force has no effect
     * (so one scenario runs in every fidelity). */
    void addModalForce(int mode, TimeFunction Q_of_t);
    /** A point force at plate point (x, y): direction (a unit vector, in F
     * when inGround is false, else in Ground; another length is refused
     * rather than rescaled) times magnitude(t) [N].
     * Applied with its exact virtual work: rigid part on F at the deformed
     * point, modal part on the carriers, and (nonlinear fidelity) the
     * in-plane part through the foreshortening: addPointLoad's path, with a
     * force f(t) times the direction. Call before realizeTopology (after
     * it, std::logic_error). */
    void addPointForce(double x_m, double y_m, const SimTK::Vec3& direction, bool inGround,
                       TimeFunction magnitude_of_t);
    class Point;
    /** A state-dependent load at plate point `point` (or (x, y) [m] in F):
     * `load` is called at every Dynamics realization with the State and the
     * point's kinematics (deformed location, velocity, normal, surface
     * angular velocity, all in Ground) and returns a force [N] and a moment
     * [N m] in Ground. The force does the exact virtual work of the deformed
     * point (rigid part on F, modal part, and in nonlinear fidelity its
     * in-plane part through the foreshortening); the moment acts on F's
     * rotation exactly and on the modes through the first-order surface
     * tilt (PlatePointLoad.h states the order). `potentialEnergy`, if given,
     * is the load's potential [J], reported by the force element's
     * calcPotentialEnergy (positions only; see PointEnergyFunction).
     * addPointForce is the special case of a time function.
     * Returns the index of the Force::Custom in the force subsystem.
     * Throws std::invalid_argument for a point outside the planform, a Point
     * of another plate or an empty load function, and std::logic_error once
     * the System's topology has been realized (add loads before
     * realizeTopology()). At realization, a non-finite force, moment or
     * energy throws std::runtime_error naming the point and the time. */
    SimTK::ForceIndex addPointLoad(const Point& point, PointLoadFunction load,
                                   PointEnergyFunction potentialEnergy = PointEnergyFunction());
    SimTK::ForceIndex addPointLoad(double x_m, double y_m, PointLoadFunction load,
                                   PointEnergyFunction potentialEnergy = PointEnergyFunction());
    /** A linear spring-damper between plate point P (deformed) and station
     * S of `body` (station_B in its body frame [m]; any body of this
     * System, Ground included): with d = p_GS − p_GP, the force on P is
     *     k (|d| − L0) d/|d| + c (ḋ · d/|d|) d/|d|,
     * the opposite force acts on the body at S, and the potential energy
     * ½ k (|d| − L0)² is reported. For L0 = 0 the spring force is k d (no
     * direction needed); the damper acts along the line, and not at all at
     * |d| = 0. A spring of positive rest length compressed to |d| = 0 has no
     * direction: realization throws std::runtime_error naming the point and
     * the time. stiffness_N_m k ≥ 0 [N/m], restLength_m L0 ≥ 0 [m],
     * damping_N_s_m c ≥ 0 [N s/m], all finite; the load goes through
     * addPointLoad's path, with its exact virtual work. Throws
     * std::invalid_argument for a bad value (named, with the allowed range),
     * a point outside the planform or a body of another System, and
     * std::logic_error once the topology has been realized. */
    SimTK::ForceIndex addPointSpring(const Point& point, const SimTK::MobilizedBody& body,
                                     const SimTK::Vec3& station_B, double stiffness_N_m,
                                     double restLength_m, double damping_N_s_m = 0);
    SimTK::ForceIndex addPointSpring(double x_m, double y_m, const SimTK::MobilizedBody& body,
                                     const SimTK::Vec3& station_B, double stiffness_N_m,
                                     double restLength_m, double damping_N_s_m = 0);

    // -------------------------------------------------------- queries ----
    /** Modal amplitudes η = S⁻¹ ζ [m kg^½] (mass-normalised modes: the
     * deflection is w = Σ φ_i η_i with φ_i in kg^-½). */
    SimTK::Vector getModalAmplitudes(const SimTK::State& state) const;
    SimTK::Vector getModalRates(const SimTK::State& state) const;
    /** η̇ into etaDot[0 .. getNumModes()), allocating nothing: for hot paths
     * (a Force, Measure or reporter called at every realization). */
    void getModalRates(const SimTK::State& state, SimTK::Real* etaDot) const;
    /** Sets η (and η̇) and the carriers' in-plane coordinates consistently,
     * so that the constraints hold exactly. */
    void setModalAmplitudes(SimTK::State& state, const SimTK::Vector& eta) const;
    void setModalRates(SimTK::State& state, const SimTK::Vector& etaDot) const;

    /** Transverse deflection w(x, y) [m] (0 in rigid fidelity). */
    double calcDeflection(const SimTK::State& state, double x_m, double y_m) const;
    /** Second-order in-plane displacement U(x, y) in F [m] (nonlinear only). */
    SimTK::Vec2 calcInPlaneDisplacement(const SimTK::State& state, double x_m, double y_m) const;
    /** Deformed location of plate point (x, y): p_FP in F and p_GP in Ground. */
    SimTK::Vec3 findPointLocationInFrame(const SimTK::State& state, double x_m, double y_m) const;
    SimTK::Vec3 findPointLocationInGround(const SimTK::State& state, double x_m, double y_m) const;
    /** Velocity of the material point in Ground, v_GP (state at Velocity). */
    SimTK::Vec3 findPointVelocityInGround(const SimTK::State& state, double x_m, double y_m) const;
    /** A material point of the plate with its mode values φ_i(x, y) and
     * foreshortening integrals H1_ij, H2_ij(x, y) evaluated once, so that its
     * deflection, location and velocity cost O(n²) multiply-adds at every
     * sample instead of a mode evaluation (makePoint checks the point). */
    class Point {
    public:
        double x_m() const { return x_; }
        double y_m() const { return y_; }

    private:
        friend class FlexiblePlate;
        double x_ = 0, y_ = 0;
        std::vector<double> phi_, H1_, H2_;  // n, n×n, n×n (H empty unless nonlinear)
    };
    /** Throws std::invalid_argument if (x, y) is outside the planform; the
     * queries below throw it for a Point made by another plate. */
    Point makePoint(double x_m, double y_m) const;
    double calcDeflection(const SimTK::State& state, const Point& point) const;
    SimTK::Vec3 findPointLocationInFrame(const SimTK::State& state, const Point& point) const;
    SimTK::Vec3 findPointLocationInGround(const SimTK::State& state, const Point& point) const;
    SimTK::Vec3 findPointVelocityInGround(const SimTK::State& state, const Point& point) const;

    /** Bending strain energy ½ ηᵀ K η [J]. */
    double calcStrainEnergy(const SimTK::State& state) const;
    /** Deformed surface for drawing: nu×nv grid over the planform (mapped
     * coordinates, row-major in v), points in Ground and deflection w [m].
     * In rigid fidelity: the flat planform on F, w = 0. */
    void calcSurfaceGrid(const SimTK::State& state, int nu, int nv,
                         std::vector<SimTK::Vec3>& points_G,
                         std::vector<double>& deflection_m) const;
    /** Largest absolute foreshortening constraint error [m] (0 unless nonlinear). */
    double calcConstraintError(const SimTK::State& state) const;

    // ------------------------------- energies and mass properties ----
    /** The plate's own kinetic energy in Ground [J]: the Simbody kinetic
     * energy of its lamina and carriers, that is the plate's part of
     * System::calcKineticEnergy (the continuum's ½ ∫ m |v_GP|² dA, exactly
     * in linear fidelity, to third order in η in nonlinear). The host body
     * B is not included. Throws std::logic_error for a State not realized
     * to Velocity stage. Together with calcStrainEnergy (the plate's elastic
     * potential) it is the plate's share of an energy balance. */
    double calcKineticEnergy(const SimTK::State& state) const;
    /** Rigid mass properties of the undeformed plate (the whole plate, as in
     * every fidelity at η = 0): mass ∫ m dA [kg], mass centre in F [m] and
     * inertia about F's origin, in F [kg m²] (thin lamina in z_F = 0:
     * I_xx = ∫ m y², I_yy = ∫ m x², I_zz = I_xx + I_yy, I_xy = −∫ m x y),
     * plus the bodies it carries (PlateModelOptions::carriedMasses). */
    SimTK::MassProperties getMassPropertiesInFrame() const;
    /** The same mass properties on the host body B: about B's origin and in
     * B's frame, the plate placed at X_BF (for controllers and payload
     * models that lump the plate onto B). */
    SimTK::MassProperties getMassPropertiesOnBody() const;

private:
    friend struct internal::PlateDataAccess;
    void requireModel(const SimTK::State& state, const char* what) const;
    void checkOwnPoint(const Point& point, const char* what) const;
    Point makePointFor(double x_m, double y_m, const char* what) const;  // checks, naming `what`
    void requireBeforeTopology(const char* what) const;
    std::shared_ptr<internal::PlateData> data_;
};

}  // namespace flexfold
