#pragma once
/** @file
 * PlatePointSupport: a point P = (x, y) of a FlexiblePlate held, as it
 * deforms, to another body of the same System (or Ground) by a holonomic
 * Constraint::Custom, without a new body.
 *
 * The deformed location of P in the plate frame F (docs/notation.md) is,
 * to the order of the plate's theory,
 *     p_FP(η) = (x + U_x, y + U_y, w),   w = φ(x, y)ᵀ η,
 *     U = −½ (ηᵀ H1(x, y) η, ηᵀ H2(x, y) η)   (nonlinear fidelity only),
 * with η = S⁻¹ ζ read from the carriers; φ, H1, H2 at P are evaluated once.
 *
 *  - ball (3 equations):      p_GP − p_GS = 0, S a station of body B;
 *  - pointInPlane (1 equation): n_B · p_BP − h = 0, a plane fixed on B
 *    (a roller: with B = Ground and n = F's z, a simple support w(P) = 0
 *    that leaves P free to slide in the plane).
 * Velocity and acceleration errors are the exact time derivatives; the
 * constraint force acts on F at the deformed point and on the modes through
 * φ(P) (and, nonlinear, H1 η, H2 η), its exact virtual work.
 *
 * Cost: each equation adds a row to Simbody's G M⁻¹ Gᵀ at every
 * realization (docs/composing.md, "Supports and bodies that follow a plate
 * point", has the measured figures). Cantilever modes carry no reaction at
 * P, so a support converges slowly with the number of modes (measured there).
 *
 * Every factory throws std::invalid_argument for a non-finite point, a point
 * outside the planform or on the clamped root edge x = 0, a body of another
 * System, the plate's own lamina or carriers as the other body, and a zero or
 * non-finite normal; and std::logic_error after the System's topology has
 * been realized. Units: SI.
 */
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

namespace flexfold {

class PlatePointSupport {
public:
    enum class Kind { Ball, PointInPlane };

    /** P coincides with station p_BS [m] (in B's body frame) of `body`
     * (Ground for a fixed support). 3 equations. */
    static PlatePointSupport ball(FlexiblePlate& plate, double x_m, double y_m,
                                  const SimTK::MobilizedBody& body, const SimTK::Vec3& p_BS);
    /** P stays on the plane {p : n·p = height} fixed on `body`, n =
     * normal_B/|normal_B| in B's body frame, height [m]. 1 equation. */
    static PlatePointSupport pointInPlane(FlexiblePlate& plate, double x_m, double y_m,
                                          const SimTK::MobilizedBody& body,
                                          const SimTK::Vec3& normal_B, double height_m);

    Kind getKind() const { return kind_; }
    /** Constraint equations it adds: 3 (ball) or 1 (pointInPlane). */
    int getNumEquations() const { return kind_ == Kind::Ball ? 3 : 1; }
    /** The plate point (x, y) [m] in F. */
    double getX_m() const { return x_; }
    double getY_m() const { return y_; }
    /** The Simbody constraint (disable or query it like any other). */
    const SimTK::Constraint& getConstraint() const;
    SimTK::ConstraintIndex getConstraintIndex() const { return index_; }

    /** Largest absolute position error [m] (state at Position). */
    double calcPositionError(const SimTK::State& state) const;
    /** The force the support exerts on the plate at P, in Ground [N]
     * (state at Acceleration). */
    SimTK::Vec3 findForceOnPlateInGround(const SimTK::State& state) const;

private:
    PlatePointSupport(const SimTK::SimbodyMatterSubsystem& matter, SimTK::ConstraintIndex index,
                      Kind kind, double x, double y, const SimTK::Vec3& normal_B)
        : matter_(&matter), index_(index), kind_(kind), x_(x), y_(y), normal_B_(normal_B) {}
    const SimTK::SimbodyMatterSubsystem* matter_;
    SimTK::ConstraintIndex index_;
    Kind kind_;
    double x_, y_;
    SimTK::Vec3 normal_B_;  // pointInPlane: unit normal in B
};

}  // namespace flexfold
