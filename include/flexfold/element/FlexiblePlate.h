#pragma once
/** @file
 * FlexiblePlate: an assumed-mode flexible plate attached to any Simbody
 * MobilizedBody (its floating frame F), built from ordinary Simbody parts.
 *
 * The plate's kinetic energy T = ½ ∫ m |v + ω×(r + U + w e_z) + U̇ + ẇ e_z|² dA
 * (w = Σ φ_j η_j, U the second-order foreshortening) is reproduced by the
 * equivalent mechanism of EquivalentMechanism.h: a rigid remainder lamina
 * welded to F plus N point-mass carriers, exactly to second order in η.
 *
 *  - Fidelity::Rigid: the whole plate is one rigid lamina welded to F.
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

#include "SimTKsimbody.h"

#include <functional>
#include <memory>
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
    int numModes = 6;  ///< Ritz modes retained, 1..PlateModel::getNumModes()
    /** Modal damping ratio per Ritz mode (one value for all, or one per
     * mode, or empty for none); each in [0, 10). */
    std::vector<double> dampingRatio;
    /** Nonlinear fidelity with a membrane-model plate only: add the quartic
     * membrane energy V4(η) (stretching the foreshortened surface cannot
     * avoid, e.g. in twist) to the elastic force element, with its exact
     * gradient. Throws std::invalid_argument otherwise. */
    bool membraneEnergy = false;
};

namespace internal {
struct PlateData;
}

/** A time function f(t) [unit of the load] used by the plate loads. */
using TimeFunction = std::function<double(double)>;

class FlexiblePlate {
public:
    /** Attaches the plate to frame (its floating frame F). Throws
     * std::invalid_argument for bad options (numModes out of range, the
     * frame body belonging to another System than forces) and when the
     * nonlinear mechanism cannot be built (see EquivalentMechanism::build). */
    FlexiblePlate(SimTK::GeneralForceSubsystem& forces, SimTK::MobilizedBody& frame,
                  std::shared_ptr<const PlateModel> model,
                  const FlexiblePlateOptions& options = FlexiblePlateOptions());

    Fidelity getFidelity() const;
    int getNumModes() const;
    const PlateModel& getPlateModel() const;
    const EquivalentMechanism& getMechanism() const;
    const SimTK::MobilizedBody& getFrame() const;
    /** The carrier bodies (empty in rigid fidelity). */
    const std::vector<SimTK::MobilizedBodyIndex>& getCarrierBodies() const;
    /** The rigid lamina welded to F (the remainder, or the whole plate). */
    SimTK::MobilizedBodyIndex getLaminaBody() const;

    // ---------------------------------------------------------- loads ----
    /** Generalized force Q(t) on Ritz mode `mode` (0-based): virtual work
     * Q δη_mode, so Q is in N kg^-½ (η in m kg^½, mass-normalised modes).
     * Call before realizeTopology. In rigid fidelity the plate has no modes
     * and the force has no effect (so one scenario runs in every fidelity). */
    void addModalForce(int mode, TimeFunction Q_of_t);
    /** A point force at plate point (x, y): direction (unit vector, in F
     * when inGround is false, else in Ground) times magnitude(t) [N].
     * Applied with its exact virtual work: rigid part on F at the deformed
     * point, modal part on the carriers, and (nonlinear fidelity) the
     * in-plane part through the foreshortening. */
    void addPointForce(double x_m, double y_m, const SimTK::Vec3& direction, bool inGround,
                       TimeFunction magnitude_of_t);

    // -------------------------------------------------------- queries ----
    /** Modal amplitudes η = S⁻¹ ζ [m kg^½] (mass-normalised modes: the
     * deflection is w = Σ φ_i η_i with φ_i in kg^-½). */
    SimTK::Vector getModalAmplitudes(const SimTK::State& state) const;
    SimTK::Vector getModalRates(const SimTK::State& state) const;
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
    /** Bending strain energy ½ ηᵀ K η [J]. */
    double calcStrainEnergy(const SimTK::State& state) const;
    /** Deformed surface for drawing: nu×nv grid over the planform (mapped
     * coordinates, row-major in v), points in Ground and deflection w [m]. */
    void calcSurfaceGrid(const SimTK::State& state, int nu, int nv,
                         std::vector<SimTK::Vec3>& points_G,
                         std::vector<double>& deflection_m) const;
    /** Largest absolute foreshortening constraint error [m] (0 unless nonlinear). */
    double calcConstraintError(const SimTK::State& state) const;

private:
    void requireModel(const SimTK::State& state, const char* what) const;
    std::shared_ptr<internal::PlateData> data_;
};

}  // namespace flexfold
