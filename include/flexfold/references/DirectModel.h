#pragma once
/** @file
 * DirectModel: the hinged flexible plate (and the paper's two-hinge folding
 * wing) written directly as Lagrange's equations in its generalized
 * coordinates q = (θ1, θ2, η), assembled by hand from the plate integrals of
 * ModalData and integrated as a plain ODE. It shares no code with the
 * equivalent mechanism (EquivalentMechanism, FlexiblePlate): it is the
 * independent oracle that FlexiblePlate must match, and the cost floor of
 * the assumed-mode formulation.
 *
 * Geometry (the FoldingWing convention, docs/notation.md). Ground G; every
 * hinge turns about the y axis of its frames, a positive angle moving the
 * outboard tip towards −z.
 *  - Single hinge: F's origin is G's origin, R_GF = R_y(θ).
 *  - Two hinges: a rigid inner panel (frame B, R_GB = R_y(θ1), origin at G's)
 *    carries the plate's frame F on the fold hinge at p_BH: p_GF = R_y(θ1) p_BH,
 *    R_GF = R_y(θ1 + θ2).
 *
 * Equations (derivation: docs/reference-models.md). With Ω = θ̇1 + θ̇2 and
 * the plate's second-order kinetic energy (theory.md, section 1.4),
 *   M(q) q̈ + h(q, q̇) = τ + Q_g(q) − [0, 0, K η + C η̇],
 *   T = ½ q̇ᵀ M(q) q̇,
 *   V = ½ ηᵀ K η − g·(mass moments),
 * where M(q) depends on θ2 and η through the plate's first moment
 * m1 = (f_x + ηᵀF0η, f_y + ηᵀF1η, aᵀη) and its inertia about the hinge
 * I_yy = J_xx + ηᵀ(2F2 + M_ff)η, and h collects the Coriolis, centrifugal
 * and gyroscopic terms (including the centrifugal stiffening −Ω²(2F2)η).
 * Fidelity::Linear drops the foreshortening forms F_k (the paper's
 * uncoupled model), Fidelity::Rigid drops the modes.
 *
 * Integrator: DormandPrince45, an adaptive explicit Runge-Kutta 5(4) pair
 * (Dormand & Prince 1980, the method of Hairer's DOPRI5 and MATLAB's ode45)
 * with the standard mixed absolute/relative error test.
 *
 * Units: SI (m, kg, s, rad, N m); modal amplitudes η in m kg^½ (mass-
 * normalised modes, as in FlexiblePlate). Bad input throws
 * std::invalid_argument naming the value and the allowed range.
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/references/KaneSpinup.h"

#include "SimTKcommon.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** How one hinge of the direct model is driven. */
struct DirectHinge {
    enum class Mode { Free, Prescribed };
    Mode mode = Mode::Free;
    /** Free hinge: applied torque τ(t, θ, θ̇) [N m] (empty: none). */
    std::function<double(double t, double angle_rad, double rate_rad_s)> torque;
    /** Prescribed hinge: θ(t) [rad], θ̇(t) [rad/s], θ̈(t) [rad/s²], all three. */
    TimeFunction angle, rate, acceleration;

    static DirectHinge free(std::function<double(double, double, double)> torque = {});
    /** A free hinge with a torque that depends on time only. */
    static DirectHinge freeWithTorque(TimeFunction torque_of_t);
    static DirectHinge prescribed(TimeFunction angle, TimeFunction rate, TimeFunction acceleration);
    /** Held at a fixed angle (prescribed, zero rate). */
    static DirectHinge locked(double angle_rad);
    /** Prescribed steady spin θ = θ0 + Ω t. */
    static DirectHinge steady(double rate_rad_s, double angle0_rad = 0);
    /** The Kane spin-up schedule times `sign` (−1: the hub of runSpinup, whose
     * axis is −y, so that a lagging tip has w < 0). */
    static DirectHinge spinup(const SpinupProfile& profile, double sign = -1);
};

/** The rigid inner panel of the two-hinge chain, in its frame B. */
struct DirectInnerPanel {
    double mass_kg = 0;                  ///< ≥ 0
    SimTK::Vec3 centerOfMass_m{0};       ///< p_BC, in B
    double inertiaAboutHinge_kg_m2 = 0;  ///< about B's y axis through B's origin, ≥ 0
    SimTK::Vec3 foldHinge_m{0};          ///< p_BH: F's origin, in B
};

struct DirectModelOptions {
    Fidelity fidelity = Fidelity::Nonlinear;
    /** Ritz modes retained: 1..basis size (0 for Fidelity::Rigid, forced). */
    int numModes = 4;
    SimTK::Vec3 gravity_G{0};  ///< [m/s²], in Ground
    /** Modal damping ratio: empty (none), one value for all, or one per mode; [0, 10). */
    std::vector<double> dampingRatio;
    /** Throws std::invalid_argument naming the bad value. */
    void validate() const;
};

/** State of the direct model: q = (hinge angles, root first; η), u = q̇. */
struct DirectState {
    double time_s = 0;
    std::vector<double> q, u;
};

/** Counters of one integration. */
struct DirectRunStats {
    long numSteps = 0;        ///< accepted steps
    long numRejected = 0;     ///< rejected steps
    long numEvaluations = 0;  ///< right-hand side evaluations
};

class DirectModel {
public:
    /** Largest number of modes (hot paths use fixed-size storage). */
    static constexpr int kMaxModes = 24;

    /** The plate on one hinge through F's origin. */
    DirectModel(std::shared_ptr<const PlateModel> plate, const DirectHinge& hinge,
                const DirectModelOptions& options = DirectModelOptions());
    /** The two-hinge chain: root hinge (θ1) carrying the inner panel, fold
     * hinge (θ2) carrying the plate. */
    DirectModel(std::shared_ptr<const PlateModel> plate, const DirectInnerPanel& inner,
                const DirectHinge& rootHinge, const DirectHinge& foldHinge,
                const DirectModelOptions& options = DirectModelOptions());
    ~DirectModel();
    DirectModel(const DirectModel&);
    DirectModel& operator=(const DirectModel&);

    int getNumHinges() const;  ///< 1 or 2
    int getNumModes() const;
    int getNumCoordinates() const;  ///< hinges + modes
    Fidelity getFidelity() const;
    const PlateModel& getPlateModel() const;

    /** Zero state at t = t0 (prescribed hinges on their schedule). */
    DirectState makeState(double t0 = 0) const;
    /** Sets η (size getNumModes()) or η̇. */
    void setModalAmplitudes(DirectState& s, const std::vector<double>& eta) const;
    void setModalRates(DirectState& s, const std::vector<double>& etaDot) const;
    /** Free hinge k: initial angle and rate (throws for a prescribed hinge). */
    void setHinge(DirectState& s, int hinge, double angle_rad, double rate_rad_s) const;
    /** Puts prescribed hinges on their schedule at s.time_s. */
    void prescribe(DirectState& s) const;

    /** Mass matrix M(q), row-major n×n into out (n = getNumCoordinates()). */
    void calcMassMatrix(const DirectState& s, std::vector<double>& out) const;
    /** Generalised accelerations q̈ of the free coordinates, and of the
     * prescribed ones from their schedule (size n). No heap allocation. */
    void calcAccelerations(double t, const double* q, const double* u, double* udot) const;
    /** Kinetic energy ½ q̇ᵀ M q̇ and potential energy (bending + gravity) [J]. */
    double calcKineticEnergy(const DirectState& s) const;
    double calcPotentialEnergy(const DirectState& s) const;
    /** Transverse deflection w(x, y) = Σ φ_j η_j [m] at plate point (x, y) in F. */
    double calcDeflection(const DirectState& s, double x_m, double y_m) const;
    /** Deformed location of plate point (x, y) in F, (x + U_x, y + U_y, w),
     * with the second-order foreshortening U (nonlinear fidelity only), and
     * in Ground [m]. (For a free hinge, w in F and the hinge angle are each
     * sensitive to small model differences, because a rigid rotation of F
     * and a deflection proportional to x move the plate almost alike; the
     * location in Ground is the well-conditioned quantity to compare.) */
    SimTK::Vec3 findPointLocationInFrame(const DirectState& s, double x_m, double y_m) const;
    SimTK::Vec3 findPointLocationInGround(const DirectState& s, double x_m, double y_m) const;
    /** Hinge torque of the drive at the state [N m] (0 when prescribed). */
    double calcHingeTorque(const DirectState& s, int hinge) const;

    /** Integrates s from s.time_s to tEnd with DormandPrince45 at the given
     * accuracy (relative and absolute tolerance), stepping exactly to every
     * multiple of reportInterval and to tEnd and calling report there (and at
     * the start). report may return false to stop. Throws std::runtime_error
     * if the step size underflows or the state turns non-finite. */
    DirectRunStats simulate(DirectState& s, double tEnd, double accuracy, double reportInterval,
                            const std::function<bool(const DirectState&)>& report = {}) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/** An adaptive explicit Runge-Kutta 5(4) pair of Dormand and Prince (FSAL,
 * 7 stages, local extrapolation), error norm
 *   err = sqrt(mean_i (e_i / (atol + rtol max(|y_i|, |y_new_i|)))²) ≤ 1,
 * step factor 0.9 err^(−1/5) limited to [0.2, 5]. setFixedStep turns the
 * error control off (for convergence-order tests). */
class DormandPrince45 {
public:
    /** ẏ = f(t, y): f(t, y, ydot), arrays of size n. */
    using Rhs = std::function<void(double t, const double* y, double* ydot)>;
    DormandPrince45(int n, Rhs f);
    void setTolerances(double relative, double absolute);
    void setFixedStep(double h);  ///< 0: adaptive (default)
    void setMaxStep(double h);    ///< 0: none
    /** Advances (t, y) to tEnd exactly. Throws std::runtime_error when the
     * step underflows or y turns non-finite. */
    void integrate(double& t, std::vector<double>& y, double tEnd);
    const DirectRunStats& getStats() const { return stats_; }
    double getLastStep() const { return hLast_; }

private:
    int n_;
    Rhs f_;
    double rtol_ = 1e-6, atol_ = 1e-6, hFixed_ = 0, hMax_ = 0, hLast_ = 0, hNext_ = 0;
    bool haveK1_ = false;
    double tK1_ = 0;
    std::vector<double> k_[7], ytmp_, ynew_, err_;
    DirectRunStats stats_;
};

/** The Kane-Ryan-Banerjee spin-up of SpinStudies.h (same beam, schedule,
 * hub sign, report times and tip point (L, c/2)) run with the direct model
 * at options.fidelity (linear, nonlinear) and options.numModes, integrated
 * at options.accuracy (options.integration is the Simbody models'). */
SpinupResult runDirectSpinup(const SpinupOptions& options);

}  // namespace flexfold
