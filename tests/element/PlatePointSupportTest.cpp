// Supports and bodies that follow a plate point (PlatePointSupport,
// PlatePointFrame), each against an independent reference: the exact
// derivatives of the constraint errors (finite differences) and Simbody's
// G against the transpose of the forces' map; the surface frame against the
// polar decomposition of the deformed surface's tangents; a propped
// cantilever against the clamped-pinned Euler-Bernoulli beam (frequencies,
// and the static sag and reaction under gravity) and against a second
// formulation (the plate's modal K and M projected onto the constraint's
// null space); two strips in series against one strip of twice the length;
// a tip body against the beam-with-tip-mass characteristic equation;
// constraint errors and energy during an undamped run; Simbody contact on a
// follower against Hertz, the plate's statics and the beam.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/element/PlatePointFrame.h"
#include "flexfold/element/PlatePointSupport.h"
#include "flexfold/element/StaticEquilibrium.h"
#include "flexfold/references/CalculixDriver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

// The SimTK using-directive stays inside this namespace: at global scope
// SimTK's generic comparison operators break Eigen's templates.
namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::PlateModel;
using flexfold::PlatePointFrame;
using flexfold::PlatePointSupport;
using testing::HasSubstr;

namespace {

// A beam-like strip: w = w(x) exactly (one chordwise function, ν = 0), with
// bending stiffness EI [N m²] and mass per length m [kg/m].
struct Strip {
    double L = 1.0, chord = 0.05, EI = 1.0, m = 1.0;
    int functions = 20;
    std::shared_ptr<const PlateModel> model() const {
        const double h = 0.002;
        flexfold::Material mat;
        mat.poissonRatio = 0;
        mat.thickness_m = h;
        mat.youngsModulus_Pa = 12 * EI / (chord * h * h * h);
        mat.density_kg_m3 = m / (chord * h);
        flexfold::PlateModelOptions o;
        o.basis = flexfold::BasisKind::Polynomial;
        o.spanwiseFunctions = functions;
        o.chordwiseFunctions = 1;
        return std::make_shared<PlateModel>(flexfold::Planform::rectangle(L, chord), mat, o);
    }
    /** ω = (βL)² sqrt(EI/(m L⁴)) for a beam of length `length`. */
    double omega(double betaL, double length) const {
        return betaL * betaL * std::sqrt(EI / (m * std::pow(length, 4)));
    }
};

std::shared_ptr<const PlateModel> genuinePlate() {
    static const std::shared_ptr<const PlateModel> model = [] {
        flexfold::Planform pf = flexfold::Planform::fromTipChord(0.3, 0.2, 0.12, 15 * Pi / 180);
        flexfold::PlateModelOptions o;
        o.spanwiseFunctions = 5;
        o.chordwiseFunctions = 3;
        return std::make_shared<PlateModel>(pf, flexfold::Material(), o);
    }();
    return model;
}

FlexiblePlateOptions options(Fidelity f, int n, double damping = -1) {
    FlexiblePlateOptions o;
    o.fidelity = f;
    o.numModes = n;
    if (damping >= 0) o.dampingRatio = {damping};
    return o;
}

const MassProperties kMassless(0, Vec3(0), Inertia(0));

// A strip clamped on a massless host welded to Ground (F = Ground's frame).
struct ClampedStrip {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld host;
    std::unique_ptr<FlexiblePlate> plate;
    ClampedStrip(const Strip& strip, std::shared_ptr<const PlateModel> model,
                 const FlexiblePlateOptions& o) {
        host =
            MobilizedBody::Weld(matter.Ground(), Transform(), Body::Rigid(kMassless), Transform());
        plate = std::make_unique<FlexiblePlate>(forces, host, model, o);
        (void)strip;
    }
};

// The state after integrating `system` from its default state to time t
// (RK-Merson, accuracy 1e-8, constraint tolerance 1e-10): a damped settle.
State settle(const MultibodySystem& system, double t) {
    State s0 = system.realizeTopology();
    RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-8);
    integ.setConstraintTolerance(1e-10);
    TimeStepper ts(system, integ);
    ts.initialize(s0);
    ts.stepTo(t);
    return integ.getState();
}

// The first `count` frequencies [rad/s] of a linearisation, leaving out the
// near-zero roots of the directions the constraints remove.
std::vector<double> elasticFrequencies(const flexfold::LinearizationResult& r, double floor,
                                       size_t count) {
    std::vector<double> w;
    for (double f : r.frequencies_Hz)
        if (2 * Pi * f > floor && w.size() < count) w.push_back(2 * Pi * f);
    return w;
}

// Second formulation: the modal K and M of the first n modes, projected onto
// the null space of the constraint rows G (each row in η).
std::vector<double> projectedFrequencies(const PlateModel& model, int n, const Eigen::MatrixXd& G) {
    const flexfold::ModalData md = model.calcModalData(n);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
    const Eigen::MatrixXd N = lu.kernel();
    const Eigen::MatrixXd Kr = N.transpose() * md.K * N, Mr = N.transpose() * md.Mff * N;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kr, Mr);
    std::vector<double> w;
    for (int i = 0; i < es.eigenvalues().size(); ++i) w.push_back(std::sqrt(es.eigenvalues()[i]));
    std::sort(w.begin(), w.end());
    return w;
}

Eigen::MatrixXd deflectionRow(const PlateModel& model, int n, double x, double y) {
    Eigen::MatrixXd G(1, n);
    for (int i = 0; i < n; ++i) G(0, i) = model.evalMode(i, x, y).w;
    return G;
}

// ------------------------------------------------ exact derivatives, G ----

// A host on a Free mobilizer carrying a plate, with a ball to a free body, a
// point in plane on another free body and a follower body: every constraint
// has a moving ancestor and moving other bodies.
struct EveryAttachment {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free host, b1, b2;
    std::unique_ptr<FlexiblePlate> plate;
    std::unique_ptr<PlatePointSupport> ball, plane;
    std::unique_ptr<PlatePointFrame> follower;
    EveryAttachment(Fidelity f, int n) {
        const MassProperties mp(2.0, Vec3(0.1, 0.05, 0.02), UnitInertia(0.3, 0.2, 0.25));
        host = MobilizedBody::Free(matter.Ground(), Transform(), Body::Rigid(mp), Transform());
        b1 = MobilizedBody::Free(matter.Ground(), Transform(), Body::Rigid(mp), Transform());
        b2 = MobilizedBody::Free(matter.Ground(), Transform(), Body::Rigid(mp), Transform());
        const Transform X_BF(Rotation(BodyRotationSequence, 0.2, XAxis, -0.3, YAxis, 0.4, ZAxis),
                             Vec3(0.05, -0.1, 0.2));
        plate = std::make_unique<FlexiblePlate>(forces, host, X_BF, genuinePlate(), options(f, n));
        const flexfold::Planform& pf = genuinePlate()->getPlanform();
        const double L = pf.span_m;
        ball = std::make_unique<PlatePointSupport>(
            PlatePointSupport::ball(*plate, L, pf.leadingEdgeY(L), b1, Vec3(0.1, -0.2, 0.05)));
        plane = std::make_unique<PlatePointSupport>(PlatePointSupport::pointInPlane(
            *plate, 0.7 * L, pf.trailingEdgeY(0.7 * L), b2, Vec3(0.3, -0.4, 1.0), 0.07));
        follower = std::make_unique<PlatePointFrame>(
            *plate, 0.8 * L, pf.leadingEdgeY(0.8 * L) + 0.4 * pf.chordAt(0.8 * L),
            MassProperties(0.3, Vec3(0.01, 0, -0.02), UnitInertia(0.01, 0.02, 0.015)));
    }
};

Vector errorsOf(const std::vector<const Constraint*>& cs, const State& s, int level) {
    std::vector<double> v;
    for (const Constraint* c : cs) {
        const Vector e = level == 0   ? c->getPositionErrorsAsVector(s)
                         : level == 1 ? c->getVelocityErrorsAsVector(s)
                                      : c->getAccelerationErrorsAsVector(s);
        for (int i = 0; i < e.size(); ++i) v.push_back(e[i]);
    }
    Vector out(int(v.size()));
    for (int i = 0; i < out.size(); ++i) out[i] = v[size_t(i)];
    return out;
}

double maxAbs(const Vector& v) {
    double m = 0;
    for (int i = 0; i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
    return m;
}

}  // namespace

TEST(PlatePointConstraints, ErrorsAreExactDerivativesAndForcesAreGTranspose) {
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        SCOPED_TRACE(flexfold::toString(f));
        EveryAttachment m(f, f == Fidelity::Rigid ? 1 : 6);
        State s = m.system.realizeTopology();
        m.system.realize(s, Stage::Model);
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> U(-1, 1);
        auto randomVec = [&](double sc) { return sc * Vec3(U(rng), U(rng), U(rng)); };
        for (const MobilizedBody* b : {(const MobilizedBody*)&m.host, (const MobilizedBody*)&m.b1,
                                       (const MobilizedBody*)&m.b2, &m.follower->getBody()}) {
            b->setQToFitTransform(s, Transform(Rotation(BodyRotationSequence, U(rng), XAxis, U(rng),
                                                        YAxis, U(rng), ZAxis),
                                               randomVec(0.3)));
            b->setUToFitVelocity(s, SpatialVec(randomVec(2), randomVec(1)));
        }
        const int n = m.plate->getNumModes();
        if (f != Fidelity::Rigid) {
            const double sc = std::sqrt(genuinePlate()->getMass_kg()) * 0.3;
            Vector eta(n), etad(n);
            for (int i = 0; i < n; ++i) {
                eta[i] = 0.05 * sc * U(rng) / (i + 1);
                etad[i] = 2 * sc * U(rng) / (i + 1);
            }
            m.plate->setModalAmplitudes(s, eta);
            m.plate->setModalRates(s, etad);
        }
        m.system.realize(s, Stage::Velocity);
        const std::vector<const Constraint*> cs = {
            &m.ball->getConstraint(), &m.plane->getConstraint(), &m.follower->getConstraint()};
        const Vector qdot = s.getQDot();
        const Vector pverr = errorsOf(cs, s, 1);
        ASSERT_EQ(pverr.size(), 10);
        // pverr = d/dt perr along q(t) = q + t q̇.
        const double h = 1e-6;
        auto at = [&](double t, int level, const Vector* u) {
            State st = s;
            st.updQ() += t * qdot;
            if (u) st.updU() = *u;
            m.system.realize(st, level == 0 ? Stage::Position : Stage::Velocity);
            return errorsOf(cs, st, level);
        };
        const Vector dperr = (at(h, 0, nullptr) - at(-h, 0, nullptr)) / (2 * h);
        EXPECT_LT(maxAbs(dperr - pverr), 1e-7 * std::max(1.0, maxAbs(pverr)))
            << "pverr " << pverr << "\nFD    " << dperr;
        // paerr with u̇ = 0 is d/dt pverr along q(t) at fixed u.
        const Vector u0 = s.getU();
        const Vector dpverr = (at(h, 1, &u0) - at(-h, 1, &u0)) / (2 * h);
        Vector pvaerr0;
        m.matter.calcConstraintAccelerationErrors(s, Vector(s.getNU(), 0.0), pvaerr0);
        // The constraints' rows among all of the system's (the nonlinear
        // plate's foreshortening constraint comes first).
        const int mp = pvaerr0.size(), first = mp - 10;  // holonomic equations only
        Vector mine(10);
        for (int i = 0; i < 10; ++i) mine[i] = pvaerr0[first + i];
        EXPECT_LT(maxAbs(mine - dpverr), 1e-6 * std::max(1.0, maxAbs(dpverr)))
            << "paerr(0) " << mine << "\nFD       " << dpverr;
        // G from the velocity errors (multiplyByG) equals the transpose of
        // the force map (multiplyByGTranspose): the forces are Gᵀλ.
        Matrix G, Gt;
        m.matter.calcG(s, G);
        m.matter.calcGTranspose(s, Gt);
        double gmax = 0, diff = 0;
        for (int i = 0; i < G.nrow(); ++i)
            for (int j = 0; j < G.ncol(); ++j) {
                gmax = std::max(gmax, std::abs(G(i, j)));
                diff = std::max(diff, std::abs(G(i, j) - Gt(j, i)));
            }
        EXPECT_LT(diff, 1e-12 * gmax);
        // And G u̇ + paerr(0) is the acceleration error for any u̇.
        Vector udot(s.getNU());
        for (int i = 0; i < udot.size(); ++i) udot[i] = U(rng);
        Vector pvaerr;
        m.matter.calcConstraintAccelerationErrors(s, udot, pvaerr);
        const Vector Gu = G * udot;
        double e = 0;
        for (int i = 0; i < mp; ++i) e = std::max(e, std::abs(pvaerr[i] - pvaerr0[i] - Gu[i]));
        EXPECT_LT(e, 1e-10 * std::max(1.0, maxAbs(Gu)));
    }
}

// The follower's frame against the rotation of the polar decomposition of
// the deformed surface's deformation gradient [t_x t_y n], the tangents by
// central differences of the nonlinear plate's deformed location (the
// surface to second order, foreshortening included): the nonlinear
// fidelity's frame is exact to second order in η (error ∝ η³), the linear
// fidelity's to first order (its missing rotation about the normal, θz, is
// second order: error ∝ η²).
TEST(PlatePointFrame, SurfaceFrameIsThePolarRotationOfTheDeformedSurface) {
    const auto model = genuinePlate();
    const flexfold::Planform& pf = model->getPlanform();
    const double x = 0.75 * pf.span_m, y = pf.leadingEdgeY(x) + 0.3 * pf.chordAt(x);
    struct One {
        MultibodySystem system;
        SimbodyMatterSubsystem matter{system};
        GeneralForceSubsystem forces{system};
        std::unique_ptr<FlexiblePlate> plate;
        std::unique_ptr<PlatePointFrame> frame;
        State s;
    };
    One lin, nl;
    for (One* o : {&lin, &nl}) {
        const Fidelity f = o == &lin ? Fidelity::Linear : Fidelity::Nonlinear;
        o->plate =
            std::make_unique<FlexiblePlate>(o->forces, o->matter.updGround(), model, options(f, 6));
        o->frame = std::make_unique<PlatePointFrame>(
            *o->plate, x, y, MassProperties(0.1, Vec3(0), UnitInertia(1e-3)));
        o->s = o->system.realizeTopology();
        o->system.realize(o->s, Stage::Model);
    }
    const double sc = std::sqrt(model->getMass_kg()) * pf.span_m;
    const double dir[6] = {0.08, -0.05, 0.06, 0.03, -0.02, 0.015};
    std::vector<double> amp, rot, errLin, errNl;
    for (double a : {0.25, 0.125, 0.0625, 0.03125}) {
        Vector eta(6);
        for (int i = 0; i < 6; ++i) eta[i] = a * dir[i] * sc;
        for (One* o : {&lin, &nl}) {
            o->plate->setModalAmplitudes(o->s, eta);
            o->system.realize(o->s, Stage::Position);
        }
        const double h = 1e-6;
        auto p = [&](double xx, double yy) {
            return nl.plate->findPointLocationInFrame(nl.s, xx, yy);
        };
        const Vec3 tx = (p(x + h, y) - p(x - h, y)) / (2 * h);
        const Vec3 ty = (p(x, y + h) - p(x, y - h)) / (2 * h);
        const Vec3 nz = (tx % ty) / (tx % ty).norm();
        Eigen::Matrix3d Fd;
        for (int i = 0; i < 3; ++i) {
            Fd(i, 0) = tx[i];
            Fd(i, 1) = ty[i];
            Fd(i, 2) = nz[i];
        }
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(Fd, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Matrix3d Rp = svd.matrixU() * svd.matrixV().transpose();
        Mat33 Rm;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Rm(i, j) = Rp(i, j);
        const Rotation Rpolar(Rm, true);
        const Transform X_lin = lin.frame->calcSurfaceFrameInPlate(lin.s);
        const Transform X_nl = nl.frame->calcSurfaceFrameInPlate(nl.s);
        amp.push_back(a);
        rot.push_back(X_nl.R().convertRotationToAngleAxis()[0]);
        errNl.push_back((~Rpolar * X_nl.R()).convertRotationToAngleAxis()[0]);
        errLin.push_back((~Rpolar * X_lin.R()).convertRotationToAngleAxis()[0]);
        // The origins: each fidelity's own deformed location of P.
        EXPECT_LT((X_nl.p() - p(x, y)).norm(), 1e-15);
        EXPECT_LT((X_lin.p() - lin.plate->findPointLocationInFrame(lin.s, x, y)).norm(), 1e-15);
    }
    auto order = [&](const std::vector<double>& e) {
        return std::log(e[0] / e[3]) / std::log(amp[0] / amp[3]);
    };
    std::printf(
        "[ surface frame ] rotation %.3g .. %.3g rad; error of the frame vs the polar "
        "rotation: nonlinear %.3g .. %.3g (order %.2f), linear %.3g .. %.3g (order %.2f)\n",
        rot[0], rot[3], errNl[0], errNl[3], order(errNl), errLin[0], errLin[3], order(errLin));
    EXPECT_GT(rot[0], 0.1);
    EXPECT_NEAR(order(errNl), 3.0, 0.15);
    EXPECT_NEAR(order(errLin), 2.0, 0.15);
    EXPECT_LT(errNl[0], 0.02 * rot[0]);
}

// ------------------------------------------------ propped cantilever ----

// Clamped at x = 0 (host welded to Ground), simply supported at the tip by a
// point-in-plane support (w(L) = 0, free to slide along the span): the
// clamped-pinned beam, βL = 3.9266, 7.0686, 10.2102. Frequencies from the
// project's linearisation of the Simbody system and, independently, from the
// plate's modal K and M projected onto the null space of the row φ(P)ᵀ.
TEST(PlatePointSupport, ProppedCantileverFrequenciesConvergeToTheClampedPinnedBeam) {
    const Strip strip;
    const auto model = strip.model();
    const double betaL[3] = {3.926602312047919, 7.068582745628732, 10.21017612281303};
    const double tipY = 0.5 * strip.chord;
    std::printf("[ propped cantilever ] modes | error of w1, w2, w3 vs clamped-pinned beam\n");
    double previous[3] = {1, 1, 1}, sixModes = 0;
    for (int n : {4, 6, 8, 12}) {
        ClampedStrip cs(strip, model, options(Fidelity::Linear, n));
        const PlatePointSupport sup = PlatePointSupport::pointInPlane(
            *cs.plate, strip.L, tipY, cs.matter.Ground(), Vec3(0, 0, 1), 0);
        EXPECT_EQ(sup.getNumEquations(), 1);
        State s = cs.system.realizeTopology();
        cs.system.realize(s, Stage::Velocity);
        const auto lin = flexfold::linearize(cs.system, s, {cs.plate.get()});
        const std::vector<double> w =
            elasticFrequencies(lin, 0.5 * strip.omega(1.8751, strip.L), 3);
        const std::vector<double> wp =
            projectedFrequencies(*model, n, deflectionRow(*model, n, strip.L, tipY));
        ASSERT_EQ(w.size(), 3u);
        double e[3];
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(w[size_t(i)] / wp[size_t(i)], 1.0, 1e-6) << n << " modes, frequency " << i;
            e[i] = w[size_t(i)] / strip.omega(betaL[i], strip.L) - 1;
            // Ritz from above, converging as modes are added.
            EXPECT_GT(e[i], -1e-6);
            EXPECT_LT(e[i], previous[i] + 1e-9) << n << " modes, frequency " << i;
            previous[i] = e[i];
        }
        std::printf("[ propped cantilever ] %2d    | %+.3e %+.3e %+.3e\n", n, e[0], e[1], e[2]);
        if (n == 6) sixModes = e[0];
    }
    // 12 modes: measured 1.1e-4, 3.9e-4, 8.1e-4 (the cantilever modes lack
    // the support's shear: errors fall as n^-3, 9.1e-4 at 6 modes).
    EXPECT_LT(previous[0], 2e-4);
    EXPECT_LT(previous[1], 6e-4);
    EXPECT_LT(previous[2], 1.2e-3);
    EXPECT_NEAR(std::log(sixModes / previous[0]) / std::log(2.0), 3.0, 0.4);
}

}  // namespace flexfold_test

namespace flexfold_test {

// The propped cantilever's static sag under its weight q = m g:
// w(x) = q x² (3L² − 5Lx + 2x²)/(48 EI) (clamp at x = 0), largest
// w_max = qL⁴/(184.6 EI) (the handbooks' 185) at x = 0.5785 L, tip reaction
// 3qL/8. Simbody: a damped settle (modal damping ratio 1) with the
// integrator; second formulation at every mode count: the modal statics
// K η = Q + Gᵀλ, G η = 0 with Q = −g a (a = ∫ m φ).
TEST(PlatePointSupport, ProppedCantileverSagAndReactionUnderGravity) {
    const Strip strip;
    const auto model = strip.model();
    const double g = 9.81, q = strip.m * g, L = strip.L, tipY = 0.5 * strip.chord;
    auto wBeam = [&](double x) {
        return q * x * x * (3 * L * L - 5 * L * x + 2 * x * x) / (48 * strip.EI);
    };
    double wRef = 0, xRef = 0;
    for (int i = 0; i <= 20000; ++i) {
        const double x = L * i / 20000.0;
        if (wBeam(x) > wRef) {
            wRef = wBeam(x);
            xRef = x;
        }
    }
    EXPECT_NEAR(xRef / L, 0.5785, 1e-4);
    EXPECT_NEAR(q * std::pow(L, 4) / (strip.EI * wRef), 184.6, 0.1);
    const double reactionRef = 3 * q * L / 8;
    // Largest sag of a deflection field sampled along the mid-chord line.
    auto largest = [&](const std::function<double(double)>& w, double& at) {
        double best = 0;
        for (int i = 0; i <= 2000; ++i) {
            const double x = L * i / 2000.0, v = -w(x);
            if (v > best) {
                best = v;
                at = x;
            }
        }
        return best;
    };
    std::printf(
        "[ propped sag ] modes | w_max error, at x/L, tip reaction error (modal statics)\n");
    double previous = 1, lastReactionError = 1;
    for (int n : {4, 6, 8, 12}) {
        const flexfold::ModalData md = model->calcModalData(n);
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + 1);
        Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
        A.topLeftCorner(n, n) = md.K;
        for (int i = 0; i < n; ++i) {
            A(i, n) = A(n, i) = model->evalMode(i, L, tipY).w;
            b[i] = -g * md.a[i];
        }
        const Eigen::VectorXd sol = A.fullPivLu().solve(b);
        auto w = [&](double x) {
            double v = 0;
            for (int i = 0; i < n; ++i) v += model->evalMode(i, x, tipY).w * sol[i];
            return v;
        };
        double at = 0;
        const double wmax = largest(w, at);
        // K η + φ ν = Q: the support's upward force R does the virtual
        // work R φᵀδη, so R = −ν.
        const double reaction = -sol[n];
        const double e = wmax / wRef - 1, er = reaction / reactionRef - 1;
        std::printf("[ propped sag ] %2d    | %+.3e  %.4f  %+.3e\n", n, e, at / L, er);
        EXPECT_LT(std::abs(e), previous + 1e-12);
        previous = std::abs(e);
        lastReactionError = er;
        EXPECT_NEAR(at / L, 0.5785, 0.01);
        if (n == 6 || n == 12) {
            // Simbody: settle with modal damping ratio 1 and compare.
            ClampedStrip cs(strip, model, options(Fidelity::Linear, n, 1.0));
            Force::UniformGravity(cs.forces, cs.matter, Vec3(0, 0, -g));
            const PlatePointSupport sup = PlatePointSupport::pointInPlane(
                *cs.plate, L, tipY, cs.matter.Ground(), Vec3(0, 0, 1), 0);
            State s = settle(cs.system, 12.0);
            cs.system.realize(s, Stage::Acceleration);
            const double wSim =
                largest([&](double x) { return cs.plate->calcDeflection(s, x, tipY); }, at);
            const double rSim = sup.findForceOnPlateInGround(s)[2];
            EXPECT_NEAR(wSim / wmax, 1.0, 1e-6) << n << " modes";
            EXPECT_NEAR(rSim / reaction, 1.0, 1e-5) << n << " modes";
            EXPECT_LT(std::abs(cs.plate->calcDeflection(s, L, tipY)), 1e-10);
            std::printf(
                "[ propped sag ] %2d    | Simbody settle: w_max error %+.3e, reaction "
                "error %+.3e\n",
                n, wSim / wRef - 1, rSim / reactionRef - 1);
        }
    }
    // 12 modes, measured: the sag to 1.7e-4, the reaction to 2.3e-5.
    EXPECT_LT(previous, 3e-4);
    EXPECT_LT(std::abs(lastReactionError), 5e-5);
}

// Two strips of length L in series, the second clamped on a follower body at
// the first one's tip (the hinge between them locked): one strip of 2L,
// Euler-Bernoulli βL = 1.8751, 4.6941, 7.8548, within the truncation error
// of the two cantilever bases (neither carries the bending moment and shear
// at the joint), converging as modes are added.
TEST(PlatePointFrame, TwoStripsInSeriesVibrateAsOneStripOfTwiceTheLength) {
    const Strip strip;
    const auto model = strip.model();
    const double betaL[3] = {1.8751040687119611, 4.6940911329741745, 7.8547574382376126};
    std::printf("[ strips in series ] modes each | error of w1, w2, w3 vs the 2L cantilever\n");
    double previous[3] = {1, 1, 1};
    for (int n : {4, 6, 8, 12}) {
        ClampedStrip cs(strip, model, options(Fidelity::Linear, n));
        PlatePointFrame joint(*cs.plate, strip.L, 0, kMassless);
        EXPECT_EQ(joint.getNumEquations(), 6);
        FlexiblePlate second(cs.forces, joint.updBody(), model, options(Fidelity::Linear, n));
        State s = cs.system.realizeTopology();
        cs.system.realize(s, Stage::Velocity);
        EXPECT_LT(joint.calcPositionError(s), 1e-15);
        const auto lin = flexfold::linearize(cs.system, s, {cs.plate.get(), &second});
        const std::vector<double> w =
            elasticFrequencies(lin, 0.1 * strip.omega(1.8751, 2 * strip.L), 3);
        ASSERT_EQ(w.size(), 3u);
        double e[3];
        for (int i = 0; i < 3; ++i) {
            e[i] = w[size_t(i)] / strip.omega(betaL[i], 2 * strip.L) - 1;
            EXPECT_GT(e[i], -1e-6);  // Ritz: from above
            EXPECT_LT(e[i], previous[i] + 1e-9) << n << " modes, frequency " << i;
            previous[i] = e[i];
        }
        std::printf("[ strips in series ] %2d         | %+.3e %+.3e %+.3e\n", n, e[0], e[1], e[2]);
    }
    // 12 modes each, measured: 4.1e-3, 1.8e-2, 2.5e-5. Slow (about 1/n for
    // the first two): the first strip's cantilever modes have no bending
    // moment at their tip, which the joint of the 2L strip carries.
    EXPECT_LT(previous[0], 5e-3);
    EXPECT_LT(previous[1], 2e-2);
    EXPECT_LT(previous[2], 5e-5);
}

namespace {
// Clamped-free beam with a tip body (mass m_t, rotary inertia J about the
// bending axis through the tip): w = A(cosh βx − cos βx) + B(sinh βx − sin βx)
// with, at x = L (Lagrange: δw'(L) and δw(L) terms),
//   EI w''(L) = J ω² w'(L),   EI w'''(L) = −m_t ω² w(L),   ω² = β⁴ EI/m.
// With ξ = βL, μ = m_t/(mL), j = J/(mL³) the 2×2 determinant in (A, B),
// divided by cosh² ξ, vanishes at the natural frequencies.
double tipMassDeterminant(double xi, double mu, double j) {
    const double ch = std::cosh(xi), sh = std::sinh(xi), c = std::cos(xi), s = std::sin(xi);
    const double j3 = j * xi * xi * xi, mx = mu * xi;
    const double a11 = (ch + c) - j3 * (sh + s), a12 = (sh + s) - j3 * (ch - c);
    const double a21 = (sh - s) + mx * (ch - c), a22 = (ch + c) + mx * (sh - s);
    return (a11 * a22 - a12 * a21) / (ch * ch);
}
double tipMassRoot(int k, double mu, double j) {
    // k-th sign change on a fine grid, then bisection.
    int found = 0;
    double lo = 1e-3, flo = tipMassDeterminant(lo, mu, j);
    for (double xi = lo + 1e-3; xi < 40; xi += 1e-3) {
        const double f = tipMassDeterminant(xi, mu, j);
        if ((f > 0) != (flo > 0) && ++found == k) {
            double a = xi - 1e-3, b = xi;
            for (int it = 0; it < 100; ++it) {
                const double m = 0.5 * (a + b);
                ((tipMassDeterminant(m, mu, j) > 0) == (tipMassDeterminant(a, mu, j) > 0) ? a : b) =
                    m;
            }
            return 0.5 * (a + b);
        }
        flo = f;
    }
    return NAN;
}
}  // namespace

// A tip body welded to a massless follower at the strip's tip: the
// clamped-free beam with a tip mass and rotary inertia (characteristic
// equation above, solved here), within 0.5 %.
TEST(PlatePointFrame, TipBodyWeldedToTheFollowerGivesTheBeamWithTipMass) {
    const Strip strip;
    const auto model = strip.model();
    const double mu = 0.3, j = 0.01;
    const double mt = mu * strip.m * strip.L, J = j * strip.m * std::pow(strip.L, 3);
    EXPECT_NEAR(tipMassRoot(1, 0, 0), 1.8751040687, 1e-8);  // no tip body: the cantilever
    const double xi[2] = {tipMassRoot(1, mu, j), tipMassRoot(2, mu, j)};
    std::printf("[ tip body ] beta L = %.6f, %.6f (cantilever 1.875104, 4.694091)\n", xi[0], xi[1]);
    std::printf("[ tip body ] modes | error of w1, w2 vs the beam with tip mass\n");
    double previous[2] = {1, 1};
    for (int n : {4, 6, 8, 12}) {
        ClampedStrip cs(strip, model, options(Fidelity::Linear, n));
        PlatePointFrame tip(*cs.plate, strip.L, 0.5 * strip.chord, kMassless);
        // Rotary inertia J about the bending axis (M's y); the others only
        // keep the body's inertia regular (no mode turns about them).
        MobilizedBody::Weld tipBody(tip.updBody(), Transform(),
                                    Body::Rigid(MassProperties(mt, Vec3(0), Inertia(J, J, 2 * J))),
                                    Transform());
        State s = cs.system.realizeTopology();
        cs.system.realize(s, Stage::Velocity);
        const auto lin = flexfold::linearize(cs.system, s, {cs.plate.get()});
        const std::vector<double> w =
            elasticFrequencies(lin, 0.1 * strip.omega(1.8751, strip.L), 2);
        ASSERT_EQ(w.size(), 2u);
        const double e1 = w[0] / strip.omega(xi[0], strip.L) - 1;
        const double e2 = w[1] / strip.omega(xi[1], strip.L) - 1;
        std::printf("[ tip body ] %2d    | %+.3e %+.3e\n", n, e1, e2);
        EXPECT_GT(e1, -1e-6);
        EXPECT_GT(e2, -1e-6);
        EXPECT_LT(e1, previous[0] + 1e-9);
        EXPECT_LT(e2, previous[1] + 1e-9);
        previous[0] = e1;
        previous[1] = e2;
    }
    // 12 modes, measured 5.6e-5 and 1.4e-2: the first within 0.5 %; the
    // second converges as 1/n (the tip inertia's moment J ω² w'(L) is what
    // the cantilever modes, free of moment at the tip, cannot carry).
    EXPECT_LT(previous[0], 5e-3);
    EXPECT_LT(previous[1], 2e-2);
}

}  // namespace flexfold_test

namespace flexfold_test {

// A ball at the propped cantilever's tip: in the linear fidelity its two
// in-plane equations are redundant with the clamp (identically zero rows of
// G; Simbody's least-squares constraint solution copes), so the frequencies
// are those of the point in plane. (Not in the nonlinear fidelity: there the
// ball also holds the tip's foreshortening U_x = −½ ∫ w_x² dx at 0, which
// the inextensible strip can satisfy only undeformed: it locks.)
TEST(PlatePointSupport, BallAtTheTipGivesThePointInPlaneFrequencies) {
    const Strip strip;
    const auto model = strip.model();
    for (Fidelity f : {Fidelity::Linear}) {
        SCOPED_TRACE(flexfold::toString(f));
        std::vector<double> w[2];
        for (int ball = 0; ball < 2; ++ball) {
            ClampedStrip cs(strip, model, options(f, 6));
            const Vec3 tip(strip.L, 0.5 * strip.chord, 0);
            const PlatePointSupport sup =
                ball ? PlatePointSupport::ball(*cs.plate, tip[0], tip[1], cs.matter.Ground(), tip)
                     : PlatePointSupport::pointInPlane(*cs.plate, tip[0], tip[1],
                                                       cs.matter.Ground(), Vec3(0, 0, 1), 0);
            EXPECT_EQ(sup.getNumEquations(), ball ? 3 : 1);
            State s = cs.system.realizeTopology();
            cs.system.realize(s, Stage::Velocity);
            EXPECT_LT(sup.calcPositionError(s), 1e-15);
            w[ball] = elasticFrequencies(flexfold::linearize(cs.system, s, {cs.plate.get()}),
                                         0.5 * strip.omega(1.8751, strip.L), 3);
        }
        ASSERT_EQ(w[0].size(), 3u);
        ASSERT_EQ(w[1].size(), 3u);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[1][size_t(i)] / w[0][size_t(i)], 1.0, 1e-6) << i;
    }
}

// An undamped swinging plate (nonlinear fidelity, on a Pin hinge under
// gravity) carrying every attachment: a follower at the tip with a pendulum
// on a Pin, a ball to a free body, and a roller keeping the trailing tip
// corner in a plane of the host. The constraint errors stay at the
// integrator's constraint tolerance and the energy is conserved.
TEST(PlatePointSupport, ConstraintErrorsStayAtToleranceAndEnergyIsConserved) {
    const auto model = genuinePlate();
    const flexfold::Planform& pf = model->getPlanform();
    const double L = pf.span_m;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
    const Rotation R_y(UnitVec3(0, 1, 0), ZAxis);  // the Pin turns about F's y, the hinge line
    MobilizedBody::Pin hinge(matter.Ground(), Transform(R_y),
                             Body::Rigid(MassProperties(0.05, Vec3(0), UnitInertia(1e-3))),
                             Transform(R_y));
    FlexiblePlate plate(forces, hinge, model, options(Fidelity::Nonlinear, 5));
    const double yMid = pf.leadingEdgeY(L) + 0.5 * pf.tipChord();
    PlatePointFrame follower(plate, L, yMid,
                             MassProperties(0.01, Vec3(0), UnitInertia(2e-5, 2e-5, 3e-5)));
    const Rotation R_x(UnitVec3(1, 0, 0), ZAxis);
    MobilizedBody::Pin pendulum(
        follower.updBody(), Transform(R_x),
        Body::Rigid(MassProperties(0.02, Vec3(0, 0, -0.05),
                                   UnitInertia(1e-4).shiftFromCentroid(Vec3(0, 0, -0.05)))),
        Transform(R_x));
    MobilizedBody::Free bob(matter.Ground(), Transform(),
                            Body::Rigid(MassProperties(0.01, Vec3(0), UnitInertia(1e-4))),
                            Transform());
    const double xBall = 0.6 * L, yBall = pf.leadingEdgeY(xBall);
    const PlatePointSupport ball = PlatePointSupport::ball(plate, xBall, yBall, bob, Vec3(0));
    // The roller holds the trailing tip corner in the host's plane z = 0
    // (w = 0 there: a propped plate on a swinging link; its ancestor moves).
    const double yRoller = pf.trailingEdgeY(L);
    const PlatePointSupport roller =
        PlatePointSupport::pointInPlane(plate, L, yRoller, hinge, Vec3(0, 0, 1), 0);

    State s = system.realizeTopology();
    system.realize(s, Stage::Model);
    hinge.setAngle(s, 0.4);
    pendulum.setAngle(s, 0.3);
    const double sc = std::sqrt(model->getMass_kg()) * L;
    Vector etad(5, 0.0);
    etad[0] = 0.3 * sc;
    etad[1] = -0.2 * sc;
    etad[3] = 0.1 * sc;
    plate.setModalRates(s, etad);
    follower.setBodyToFollow(s);
    system.realize(s, Stage::Position);
    bob.setQToFitTranslation(s, plate.findPointLocationInGround(s, xBall, yBall));
    system.realize(s, Stage::Velocity);
    bob.setUToFitLinearVelocity(s, plate.findPointVelocityInGround(s, xBall, yBall));
    system.realize(s, Stage::Velocity);
    // Positions satisfied (η = 0); the velocities the integrator projects.
    for (const double e :
         {ball.calcPositionError(s), roller.calcPositionError(s), follower.calcPositionError(s)})
        EXPECT_LT(e, 1e-14);

    RungeKuttaMersonIntegrator integ(system);
    const double tol = 1e-9;
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(tol);
    TimeStepper ts(system, integ);
    ts.initialize(s);
    const double E0 = system.calcEnergy(integ.getState());
    double kMax = 0, dE = 0, perr = 0, verr = 0, tipMax = 0;
    for (int k = 1; k <= 30; ++k) {
        ts.stepTo(0.01 * k);
        const State& st = integ.getState();
        system.realize(st, Stage::Velocity);
        kMax = std::max(kMax, system.calcKineticEnergy(st));
        dE = std::max(dE, std::abs(system.calcEnergy(st) - E0));
        perr = std::max({perr, ball.calcPositionError(st), roller.calcPositionError(st),
                         follower.calcPositionError(st)});
        verr = std::max(verr, maxAbs(st.getUErr()));
        tipMax = std::max(tipMax, std::abs(plate.calcDeflection(st, L, yMid)));
    }
    std::printf(
        "[ energy run ] 0.3 s, %d steps: largest position error %.2e (tolerance %.0e), "
        "velocity error %.2e, energy change %.2e J of kinetic energy up to %.3g J, tip "
        "deflection up to %.3g m\n",
        integ.getNumStepsTaken(), perr, tol, verr, dE, kMax, tipMax);
    // Simbody projects when the RMS of the errors exceeds the tolerance: the
    // largest single error may be a little above it.
    EXPECT_LT(perr, 3 * tol);
    EXPECT_LT(verr, 10 * tol);
    EXPECT_LT(dE, 1e-7 * kMax);
    EXPECT_GT(tipMax, 1e-4);
}

// Every bad input is refused at the call with a message naming the value and
// what is allowed.
TEST(PlatePointSupport, BadInputsAreRefusedWithMessages) {
    const Strip strip;
    const auto model = strip.model();
    ClampedStrip cs(strip, model, options(Fidelity::Linear, 4));
    FlexiblePlate& plate = *cs.plate;
    const MobilizedBody& G = cs.matter.Ground();
    using flexfold::PlatePointSupport;
    auto throwsArg = [](const std::function<void()>& f, const std::vector<std::string>& parts) {
        try {
            f();
            ADD_FAILURE() << "no exception";
        } catch (const std::invalid_argument& e) {
            for (const std::string& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
        } catch (const std::exception& e) {
            ADD_FAILURE() << "wrong exception type: " << e.what();
        }
    };
    throwsArg([&] { PlatePointSupport::ball(plate, 1.2, 0.01, G, Vec3(0)); },
              {"PlatePointSupport::ball", "(1.2, 0.01) m is outside the planform", "x in [0, 1]"});
    throwsArg([&] { PlatePointSupport::pointInPlane(plate, 0.5, 0.08, G, Vec3(0, 0, 1), 0); },
              {"pointInPlane", "outside the planform", "y in [0, 0.05]"});
    throwsArg([&] { PlatePointSupport::pointInPlane(plate, 0, 0.02, G, Vec3(0, 0, 1), 0); },
              {"clamped root edge x = 0", "redundant with the clamp", "allowed: 0 < x <= 1 m"});
    throwsArg([&] { PlatePointSupport::ball(plate, NAN, 0.02, G, Vec3(0)); },
              {"(nan, 0.02) m is not finite"});
    throwsArg([&] { PlatePointSupport::ball(plate, 1, 0.02, G, Vec3(0, INFINITY, 0)); },
              {"p_BS = (0, inf, 0) is not finite"});
    throwsArg([&] { PlatePointSupport::pointInPlane(plate, 1, 0.02, G, Vec3(0), 0); },
              {"normal_B = (0, 0, 0) must be a non-zero vector"});
    throwsArg([&] { PlatePointSupport::pointInPlane(plate, 1, 0.02, G, Vec3(0, 0, 1), NAN); },
              {"height_m = nan is not finite"});
    throwsArg(
        [&] {
            PlatePointSupport::ball(plate, 1, 0.02,
                                    cs.matter.getMobilizedBody(plate.getLaminaBody()), Vec3(0));
        },
        {"the plate's own lamina or one of its carriers"});
    {
        MultibodySystem other;
        SimbodyMatterSubsystem otherMatter(other);
        throwsArg([&] { PlatePointSupport::ball(plate, 1, 0.02, otherMatter.Ground(), Vec3(0)); },
                  {"belongs to another System than the plate"});
    }
    throwsArg([&] { PlatePointFrame(plate, 1, 0.02, MassProperties(-1, Vec3(0), Inertia(1))); },
              {"PlatePointFrame", "mass -1 kg is negative", "allowed: mass >= 0"});
    throwsArg([&] { PlatePointFrame(plate, 1.5, 0.02, kMassless); },
              {"PlatePointFrame", "outside the planform"});

    // After realizeTopology: refused at the call, naming what to do.
    PlatePointFrame frame(plate, 1, 0.02, MassProperties(0.1, Vec3(0), UnitInertia(1e-3)));
    EXPECT_THAT([&] { frame.calcSurfaceFrameInPlate(State()); },
                testing::ThrowsMessage<std::logic_error>(HasSubstr("not realized to Model")));
    cs.system.realizeTopology();
    EXPECT_THAT([&] { PlatePointSupport::ball(plate, 1, 0.02, G, Vec3(0)); },
                testing::ThrowsMessage<std::logic_error>(
                    AllOf(HasSubstr("system.systemTopologyHasBeenRealized()"),
                          HasSubstr("before realizeTopology()"))));
    EXPECT_THAT(
        [&] { PlatePointFrame(plate, 1, 0.02, kMassless); },
        testing::ThrowsMessage<std::logic_error>(HasSubstr("topology has already been realized")));
}

// A follower whose own and welded mass properties leave its Free mobilizer
// singular is refused at realizeTopology (a Pin child does not help); a
// welded tip body or a plate hosted on it makes it regular.
TEST(PlatePointFrame, MasslessFollowerIsRefusedUnlessSomethingMassiveIsWeldedToIt) {
    const Strip strip;
    const auto model = strip.model();
    for (int variant = 0; variant < 4; ++variant) {
        SCOPED_TRACE(variant);
        ClampedStrip cs(strip, model, options(Fidelity::Linear, 4));
        const MassProperties mp =
            variant == 1 ? MassProperties(0.1, Vec3(0), Inertia(0)) : kMassless;
        PlatePointFrame frame(*cs.plate, strip.L, 0, mp);
        if (variant == 2)  // a pendulum on a Pin: its axis is still free
            MobilizedBody::Pin(
                frame.updBody(), Transform(),
                Body::Rigid(MassProperties(0.1, Vec3(0, 0, -0.1),
                                           UnitInertia(1e-3).shiftFromCentroid(Vec3(0, 0, -0.1)))),
                Transform());
        if (variant == 3)
            MobilizedBody::Weld(frame.updBody(), Transform(Vec3(0.01, 0, 0)),
                                Body::Rigid(MassProperties(0.1, Vec3(0), UnitInertia(1e-3))),
                                Transform());
        if (variant < 3) {
            EXPECT_THAT([&] { cs.system.realizeTopology(); },
                        testing::ThrowsMessage<std::logic_error>(
                            AllOf(HasSubstr("Simbody's mass matrix singular"),
                                  HasSubstr("weld a body with mass and inertia to it"))));
        } else {
            State s = cs.system.realizeTopology();
            cs.system.realize(s, Stage::Acceleration);
            EXPECT_TRUE(std::isfinite(s.getUDot()[0]));
        }
    }
}

}  // namespace flexfold_test

namespace flexfold_test {

namespace {
// CalculiX frequencies [rad/s] of the clamped plate with w = 0 also at the
// node nearest (xs, ys): the driver's frequency deck with one more
// *BOUNDARY line, run by hand, eigenvalues read from job.dat.
std::vector<double> calculixWithPointSupport(const flexfold::Planform& pf,
                                             const flexfold::Material& mat,
                                             const flexfold::FeMeshOptions& mo, int numModes,
                                             double xs, double ys) {
    namespace fs = std::filesystem;
    const flexfold::FeMesh mesh = flexfold::CalculixDriver::buildMesh(pf, mo);
    size_t best = 0;
    for (size_t k = 1; k < mesh.nodes.size(); ++k)
        if ((mesh.nodes[k] - Vec2(xs, ys)).norm() < (mesh.nodes[best] - Vec2(xs, ys)).norm())
            best = k;
    EXPECT_LT((mesh.nodes[best] - Vec2(xs, ys)).norm(), 1e-12);
    std::ostringstream deck;
    flexfold::CalculixDriver::writeDeck(deck, flexfold::CalculixDriver::DeckKind::Frequency, pf,
                                        mat, mo, numModes);
    std::string text = deck.str();
    const std::string clamp = "*BOUNDARY\nNROOT, 1, 6\n";
    const size_t at = text.find(clamp);
    EXPECT_NE(at, std::string::npos);
    text.insert(at + clamp.size(), std::to_string(best + 1) + ", 3, 3\n");
    const fs::path dir =
        fs::temp_directory_path() / ("flexfold-support-" + std::to_string(std::rand()) + "-" +
                                     std::to_string(int(std::abs(xs * 1e6))));
    fs::create_directories(dir);
    std::ofstream(dir / "job.inp") << text;
    const std::string cmd = "cd '" + dir.string() + "' && '" +
                            flexfold::CalculixDriver::findExecutable() + "' -i job > ccx.log 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(dir / "job.dat");
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::vector<double> w;
    for (size_t k = 0; k < lines.size(); ++k) {
        if (lines[k].find("E I G E N V A L U E   O U T P U T") == std::string::npos) continue;
        w.clear();
        for (size_t r = k + 1; r < lines.size(); ++r) {
            std::istringstream ls(lines[r]);
            int mode;
            double eig;
            if (!(ls >> mode >> eig)) {
                if (!w.empty()) break;
                continue;
            }
            w.push_back(std::sqrt(eig));
        }
    }
    fs::remove_all(dir);
    return w;
}
}  // namespace

// A swept tapered plate (not a beam), clamped at its root and simply
// supported at its trailing tip corner, against CalculiX (S8R shells, the
// driver's deck with the corner node's w held): the same offset from
// CalculiX as the unsupported plate's, plus the support's truncation error.
TEST(PlatePointSupport, SweptPlateWithATipCornerSupportMatchesCalculix) {
    if (!flexfold::CalculixDriver::isAvailable()) GTEST_SKIP() << "ccx not found";
    flexfold::Planform pf = flexfold::Planform::fromTipChord(0.3, 0.2, 0.12, 20 * Pi / 180);
    const flexfold::Material mat;  // 10 GPa, ν 0.3, 1600 kg/m³, 2 mm
    flexfold::PlateModelOptions o;
    o.spanwiseFunctions = 8;
    o.chordwiseFunctions = 6;
    const auto model = std::make_shared<PlateModel>(pf, mat, o);
    const double xs = pf.span_m, ys = pf.trailingEdgeY(pf.span_m);
    const flexfold::FeMeshOptions mo = flexfold::FeMeshOptions::graded(16, 12);
    const std::vector<double> wFree =
        flexfold::CalculixDriver().calcFrequencies(pf, mat, 4, mo).omega_rad_s;
    const std::vector<double> wFe = calculixWithPointSupport(pf, mat, mo, 4, xs, ys);
    ASSERT_GE(wFe.size(), 3u);
    ASSERT_GE(wFree.size(), 3u);
    std::printf(
        "[ swept plate ] CalculiX supported: %.2f %.2f %.2f rad/s (unsupported %.2f %.2f "
        "%.2f)\n",
        wFe[0], wFe[1], wFe[2], wFree[0], wFree[1], wFree[2]);
    std::printf(
        "[ swept plate ] modes | error vs CalculiX: unsupported w1..w3 | supported w1..w3\n");
    double previous[3] = {1, 1, 1};
    for (int n : {6, 12, 24, 48}) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        FlexiblePlate plate(forces, matter.updGround(), model, options(Fidelity::Linear, n));
        PlatePointSupport::pointInPlane(plate, xs, ys, matter.Ground(), Vec3(0, 0, 1), 0);
        State s = system.realizeTopology();
        system.realize(s, Stage::Velocity);
        const std::vector<double> w = elasticFrequencies(
            flexfold::linearize(system, s, {&plate}), 0.5 * model->getNaturalFrequency_rad_s(0), 3);
        ASSERT_EQ(w.size(), 3u);
        double ef[3], es[3];
        for (int i = 0; i < 3; ++i) {
            ef[i] = model->getNaturalFrequency_rad_s(i) / wFree[size_t(i)] - 1;
            es[i] = w[size_t(i)] / wFe[size_t(i)] - 1;
        }
        std::printf("[ swept plate ] %2d    | %+.2e %+.2e %+.2e | %+.2e %+.2e %+.2e\n", n, ef[0],
                    ef[1], ef[2], es[0], es[1], es[2]);
        for (int i = 0; i < 3; ++i) {
            EXPECT_LT(es[i], previous[i] + 1e-9) << n << " modes, frequency " << i;
            previous[i] = es[i];
        }
    }
    // Measured above CalculiX: 6.2e-3, 2.5e-3, 1.3e-2 at 24 modes, 2.6e-3,
    // 2.0e-3, 3.7e-3 at 48 (the unsupported plate: 1.9e-4, 2.7e-3, 7.9e-4):
    // a point support on a plate converges slowly, its reaction a point load.
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(previous[i]), 0.01) << i;
}

}  // namespace flexfold_test

namespace flexfold_test {

// A second support built on a follower body with an ordinary Simbody call
// (Constraint::PointInPlane between Ground and the follower's origin) is the
// point-in-plane support: the same propped-cantilever frequencies (the
// follower carries 1e-6 of the strip's mass, which it needs to be regular).
TEST(PlatePointFrame, SimbodyConstraintOnTheFollowerIsTheSupport) {
    const Strip strip;
    const auto model = strip.model();
    const double tipY = 0.5 * strip.chord;
    std::vector<double> w[2];
    for (int viaFollower = 0; viaFollower < 2; ++viaFollower) {
        ClampedStrip cs(strip, model, options(Fidelity::Linear, 6));
        std::unique_ptr<PlatePointFrame> tip;
        if (viaFollower) {
            tip = std::make_unique<PlatePointFrame>(
                *cs.plate, strip.L, tipY, MassProperties(1e-6, Vec3(0), UnitInertia(1e-4)));
            Constraint::PointInPlane(cs.matter.updGround(), UnitVec3(0, 0, 1), 0, tip->updBody(),
                                     Vec3(0));
        } else {
            PlatePointSupport::pointInPlane(*cs.plate, strip.L, tipY, cs.matter.Ground(),
                                            Vec3(0, 0, 1), 0);
        }
        State s = cs.system.realizeTopology();
        cs.system.realize(s, Stage::Velocity);
        w[viaFollower] = elasticFrequencies(flexfold::linearize(cs.system, s, {cs.plate.get()}),
                                            0.5 * strip.omega(1.8751, strip.L), 3);
    }
    ASSERT_EQ(w[0].size(), 3u);
    ASSERT_EQ(w[1].size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[1][size_t(i)] / w[0][size_t(i)], 1.0, 1e-5) << i;
}

}  // namespace flexfold_test

namespace flexfold_test {

// Issue 22's cross-check: the same tip body (mass, rotary inertia) given to
// the plate's Ritz model (PlateModelOptions::carriedMasses, item 2) and
// welded to a follower of the tip (PlatePointFrame, item 3) gives the same
// frequencies: the first to the follower's truncation error, the second
// converging as the follower's modes are added (the cantilever modes carry
// no tip moment, so that side converges as 1/n), and the carried-mass model
// on the beam with tip mass of the characteristic equation.
TEST(PlatePointFrame, TipBodyOnAFollowerGivesTheFrequenciesOfTheCarriedMass) {
    const Strip strip;
    const double mu = 0.3, j = 0.01;
    const double mt = mu * strip.m * strip.L, J = j * strip.m * std::pow(strip.L, 3);
    // A flat body (Izz = Ixx + Iyy): exact in the carried-mass model.
    flexfold::CarriedMass body;
    body.x_m = strip.L;
    body.y_m = 0.5 * strip.chord;
    body.mass_kg = mt;
    body.inertia_kg_m2 = {J, J, 2 * J, 0, 0, 0};
    Strip carried = strip;
    carried.functions = 12;
    const auto bare = carried.model();
    flexfold::PlateModelOptions po = bare->getOptions();
    po.carriedMasses = {body};
    const auto withBody =
        std::make_shared<PlateModel>(bare->getPlanform(), bare->getMaterial(), po);
    const double beam[2] = {strip.omega(tipMassRoot(1, mu, j), strip.L),
                            strip.omega(tipMassRoot(2, mu, j), strip.L)};
    double ritz[2];
    {
        ClampedStrip cs(strip, withBody, options(Fidelity::Linear, 6));
        State s = cs.system.realizeTopology();
        cs.system.realize(s, Stage::Velocity);
        const std::vector<double> w = elasticFrequencies(
            flexfold::linearize(cs.system, s, {cs.plate.get()}), 0.1 * beam[0], 2);
        ASSERT_EQ(w.size(), 2u);
        ritz[0] = w[0];
        ritz[1] = w[1];
    }
    std::printf("[ carried vs follower ] carried mass: w1, w2 = %.6f, %.6f rad/s "
                "(beam with tip mass %.6f, %.6f)\n",
                ritz[0], ritz[1], beam[0], beam[1]);
    EXPECT_NEAR(ritz[0] / beam[0], 1, 1e-6);
    EXPECT_NEAR(ritz[1] / beam[1], 1, 1e-6);
    double previous = 1;
    for (int n : {4, 8, 12}) {
        ClampedStrip cs(strip, strip.model(), options(Fidelity::Linear, n));
        PlatePointFrame tip(*cs.plate, strip.L, 0.5 * strip.chord, kMassless);
        MobilizedBody::Weld tipBody(tip.updBody(), Transform(),
                                    Body::Rigid(MassProperties(mt, Vec3(0), Inertia(J, J, 2 * J))),
                                    Transform());
        State s = cs.system.realizeTopology();
        cs.system.realize(s, Stage::Velocity);
        const std::vector<double> w = elasticFrequencies(
            flexfold::linearize(cs.system, s, {cs.plate.get()}), 0.1 * beam[0], 2);
        ASSERT_EQ(w.size(), 2u);
        const double d1 = w[0] / ritz[0] - 1, d2 = w[1] / ritz[1] - 1;
        std::printf("[ carried vs follower ] %2d modes: follower / carried - 1 = %+.3e, %+.3e\n",
                    n, d1, d2);
        EXPECT_LT(std::abs(d1), 5e-3) << n;
        EXPECT_LT(d2, previous) << n;  // converging from above (Rayleigh-Ritz)
        EXPECT_GT(d2, -1e-6) << n;
        previous = d2;
    }
    EXPECT_LT(previous, 2e-2);
}

// Issue 22, a body off the plate's plane (a store below it: centre offset
// h along z, rotary inertia): the flexible fidelities refuse it as a carried
// mass and name the follower; welded to a PlatePointFrame it gives the Ritz
// model's frequencies with the same CarriedMass (PlateModel takes it in its
// modes). With the follower on the bare plate's n modes the two agree
// within the truncation error and, with every mode of the basis retained
// (the same function space), to the linearisation's accuracy. References:
// on the strip the beam with tip mass of the characteristic equation, whose
// tip body now has the rotary inertia J_yy + m h² (the centre swings along
// x by −h w'(L)); the in-plane point mass (the linear fidelity takes it as
// a carried mass: a flat body) is the control.
struct CarriedBody {
    double m;
    Vec3 d;     // P to the centre, in F [m]
    Mat33 I_C;  // about the centre, in F's axes [kg m²]
    flexfold::CarriedMass carried(double x, double y) const {
        flexfold::CarriedMass c;
        c.x_m = x;
        c.y_m = y;
        c.mass_kg = m;
        c.centreOffset_m = {d[0], d[1], d[2]};
        c.inertia_kg_m2 = {I_C(0, 0), I_C(1, 1), I_C(2, 2), I_C(0, 1), I_C(0, 2), I_C(1, 2)};
        return c;
    }
    // Welded to the follower: M's frame is the surface frame at P (F's axes
    // when undeformed), so the body's mass properties about M's origin.
    MassProperties onFollower() const {
        const Inertia I(I_C);
        return MassProperties(m, d, I.shiftFromMassCenter(d, m));
    }
};

// Linearised frequencies [rad/s] of `model` clamped on Ground with `body`
// welded to a follower at (x, y), n modes, linear fidelity.
std::vector<double> followerFrequencies(std::shared_ptr<const PlateModel> model, int n, double x,
                                        double y, const CarriedBody& body, double floor,
                                        size_t count) {
    ClampedStrip cs(Strip(), model, options(Fidelity::Linear, n));
    PlatePointFrame frame(*cs.plate, x, y, kMassless);
    MobilizedBody::Weld store(frame.updBody(), Transform(), Body::Rigid(body.onFollower()),
                              Transform());
    State s = cs.system.realizeTopology();
    cs.system.realize(s, Stage::Velocity);
    return elasticFrequencies(flexfold::linearize(cs.system, s, {cs.plate.get()}), floor, count);
}

std::shared_ptr<const PlateModel> withBody(const PlateModel& bare, const flexfold::CarriedMass& c) {
    flexfold::PlateModelOptions o = bare.getOptions();
    o.carriedMasses = {c};
    return std::make_shared<PlateModel>(bare.getPlanform(), bare.getMaterial(), o);
}

TEST(PlatePointFrame, OffPlaneBodyOnAFollowerGivesTheRitzFrequenciesOfTheCarriedMass) {
    Strip strip;
    strip.functions = 12;
    const auto bare = strip.model();
    const double L = strip.L, yP = 0.5 * strip.chord, mu = 0.3;
    const double mt = mu * strip.m * L, h = -0.1 * L, Jyy = 0.004 * strip.m * std::pow(L, 3);
    // A store 0.1 L below the tip: I_C = diag(Jyy, Jyy, Jyy / 2) (any
    // physical inertia; only Jyy enters a strip's bending).
    const CarriedBody store{mt, Vec3(0, 0, h), Mat33(Jyy, 0, 0, 0, Jyy, 0, 0, 0, 0.5 * Jyy)};
    // The control: a flat body in the plane (Izz = Ixx + Iyy; the follower
    // needs some rotary inertia, or Simbody's mass matrix is singular).
    const double Jc = 1e-4 * strip.m * std::pow(L, 3);
    const CarriedBody flat{mt, Vec3(0), Mat33(Jc, 0, 0, 0, Jc, 0, 0, 0, 2 * Jc)};
    const double floor = 0.1 * strip.omega(1.8751, L);
    struct Case {
        const char* name;
        const CarriedBody& body;
        double j;  // J/(m L³) of the beam's tip body
    };
    const Case cases[2] = {{"store below the tip", store, (Jyy + mt * h * h) / (strip.m * L * L * L)},
                           {"flat body in the plane (control)", flat, Jc / (strip.m * L * L * L)}};
    double ritzOf[2][3];
    for (int k = 0; k < 2; ++k) {
        const Case& c = cases[k];
        const auto ritz = withBody(*bare, c.body.carried(L, yP));
        std::printf("[ off-plane body ] %s:\n", c.name);
        for (int i = 0; i < 3; ++i) {
            ritzOf[k][i] = ritz->getNaturalFrequency_rad_s(i);
            const double beam = strip.omega(tipMassRoot(i + 1, mu, c.j), L);
            // The Ritz model with the body against the beam with tip mass.
            EXPECT_NEAR(ritzOf[k][i] / beam, 1.0, 2e-6) << c.name << ", frequency " << i;
            std::printf("[ off-plane body ]   Ritz w%d = %.6f rad/s, beam with tip body %.6f\n",
                        i + 1, ritzOf[k][i], beam);
        }
        double previous = 1;
        for (int n : {4, 8, 12}) {
            const std::vector<double> w = followerFrequencies(bare, n, L, yP, c.body, floor, 3);
            ASSERT_EQ(w.size(), 3u);
            double e[3], worst = 0;
            for (int i = 0; i < 3; ++i) {
                e[i] = w[size_t(i)] / ritzOf[k][i] - 1;
                EXPECT_GT(e[i], -2e-6) << c.name << ", " << n << " modes";  // Ritz: from above
                worst = std::max(worst, e[i]);
            }
            std::printf("[ off-plane body ]   follower, %2d modes: / Ritz - 1 = %+.3e %+.3e %+.3e\n",
                        n, e[0], e[1], e[2]);
            EXPECT_LT(worst, previous + 1e-9) << c.name << ", " << n << " modes";
            previous = worst;
        }
        // 12 modes = the whole basis: the follower spans the same space.
        EXPECT_LT(previous, 2e-6) << c.name;
    }
    // The offset matters: the store's frequencies are far from the flat
    // body's, beyond the truncation error above.
    EXPECT_LT(ritzOf[0][0], (1 - 5e-3) * ritzOf[1][0]);
    EXPECT_LT(ritzOf[0][1], (1 - 5e-2) * ritzOf[1][1]);

    // The same strip on a free hinge about F's y axis (the fold hinge): the
    // modes now exchange angular momentum with the hinge, and the store's
    // share of it is the in-plane momentum −m h w'(L) at lever arm h that
    // the carriers cannot carry. Reference: the Ritz model's modal data with
    // the store, the hinge's inertia I_yy and the coupling −b (the angular
    // momentum about y per unit η̇): M = [[I_yy, −bᵀ], [−b, M_ff]],
    // K = diag(0, K); the follower: the bare strip's 12 modes and the pin.
    // The flat body again as the control.
    for (int k = 0; k < 2; ++k) {
        const CarriedBody& hb = cases[k].body;
        const auto hingedModel = withBody(*bare, hb.carried(L, yP));
        const flexfold::ModalData md = hingedModel->calcModalData(12);
        Eigen::MatrixXd M = Eigen::MatrixXd::Zero(13, 13), K = Eigen::MatrixXd::Zero(13, 13);
        M(0, 0) = md.secondMoment(0, 0) + md.carriedSecondMoment(0, 0) +
                  md.carriedSecondMoment(2, 2);
        M.block(1, 0, 12, 1) = -md.b;
        M.block(0, 1, 1, 12) = -md.b.transpose();
        M.block(1, 1, 12, 12) = md.Mff;
        K.block(1, 1, 12, 12) = md.K;
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
        std::vector<double> ref;
        for (int i = 0; i < 13; ++i)
            if (es.eigenvalues()[i] > floor * floor) ref.push_back(std::sqrt(es.eigenvalues()[i]));
        ASSERT_GE(ref.size(), 3u);

        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        MobilizedBody::Pin hinge(matter.Ground(), Transform(), Body::Rigid(kMassless), Transform());
        // F's y along the pin's z: the strip swings about its root line.
        FlexiblePlate plate(forces, hinge, Transform(Rotation(Pi / 2, XAxis)), bare,
                            options(Fidelity::Linear, 12));
        PlatePointFrame frame(plate, L, yP, kMassless);
        MobilizedBody::Weld body(frame.updBody(), Transform(), Body::Rigid(hb.onFollower()),
                                 Transform());
        State st = system.realizeTopology();
        system.realize(st, Stage::Velocity);
        // linearize() does not move the follower with the perturbed η (its
        // perturbed states violate the attachment by O(step)): with the hinge
        // free that costs a relative error of about 20 times the relative
        // step (2e-5 at the default 1e-6, 2e-7 at 1e-7, measured), hence 1e-8.
        const std::vector<double> w = elasticFrequencies(
            flexfold::linearize(system, st, {&plate}, {{hinge.getMobilizedBodyIndex(), 0}}, 1e-8),
            floor, 3);
        ASSERT_EQ(w.size(), 3u);
        std::printf("[ off-plane body ] %s, hinge free: follower %.6f %.6f %.6f rad/s, "
                    "Ritz modal data %.6f %.6f %.6f (clamped %.6f %.6f %.6f)\n",
                    cases[k].name, w[0], w[1], w[2], ref[0], ref[1], ref[2], ritzOf[k][0],
                    ritzOf[k][1], ritzOf[k][2]);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(w[size_t(i)] / ref[size_t(i)], 1.0, 1e-6)
                << cases[k].name << ", hinged, frequency " << i;
        EXPECT_GT(ref[0], 1.5 * ritzOf[k][0]);  // the hinge changes the modes
    }

    // The flexible fidelities refuse the store as a carried mass, naming the
    // follower as the way that works.
    const auto stripWithStore = withBody(*bare, store.carried(L, yP));
    for (Fidelity f : {Fidelity::Linear, Fidelity::Nonlinear}) {
        try {
            ClampedStrip cs(strip, stripWithStore, options(f, 4));
            ADD_FAILURE() << "not refused";
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr("the modes move mass in the plate's plane"));
            EXPECT_THAT(e.what(), HasSubstr("PlatePointFrame"));
            EXPECT_THAT(e.what(), HasSubstr("MobilizedBody::Weld"));
        }
    }
}

// The same on a swept plate: a store off the plane, beside the tip's
// mid-chord and with products of inertia Ixz, Iyz, at a point of the tip
// edge. Its first four frequencies, follower on the bare plate's modes
// against the Ritz model with the CarriedMass (15 functions).
TEST(PlatePointFrame, OffPlaneBodyOnASweptPlateFollowerGivesTheRitzFrequencies) {
    const auto bare = genuinePlate();
    const flexfold::Planform& pf = bare->getPlanform();
    const double x = pf.span_m, y = pf.leadingEdgeY(x) + 0.3 * pf.chordAt(x);
    const double mPlate = bare->getMass_kg();
    const CarriedBody store{0.3 * mPlate, Vec3(0.01, 0.02, -0.03),
                            Mat33(4e-5, 1e-6, 3e-6, 1e-6, 5e-5, -2e-6, 3e-6, -2e-6, 3e-5)};
    const auto ritz = withBody(*bare, store.carried(x, y));
    const int all = bare->getNumModes();
    ASSERT_EQ(all, 15);
    const double floor = 0.1 * bare->getNaturalFrequency_rad_s(0);
    std::printf("[ off-plane body, swept plate ] Ritz: %.3f %.3f %.3f %.3f rad/s\n",
                ritz->getNaturalFrequency_rad_s(0), ritz->getNaturalFrequency_rad_s(1),
                ritz->getNaturalFrequency_rad_s(2), ritz->getNaturalFrequency_rad_s(3));
    double previous = 1;
    for (int n : {6, 10, all}) {
        const std::vector<double> w = followerFrequencies(bare, n, x, y, store, floor, 4);
        ASSERT_EQ(w.size(), 4u);
        double worst = 0;
        std::printf("[ off-plane body, swept plate ] follower, %2d modes: / Ritz - 1 =", n);
        for (int i = 0; i < 4; ++i) {
            const double e = w[size_t(i)] / ritz->getNaturalFrequency_rad_s(i) - 1;
            EXPECT_GT(e, -2e-6) << n << " modes, frequency " << i;
            worst = std::max(worst, e);
            std::printf(" %+.3e", e);
        }
        std::printf("\n");
        EXPECT_LT(worst, previous + 1e-9) << n << " modes";
        previous = worst;
    }
    EXPECT_LT(previous, 2e-6);  // every mode of the basis: the same space
}


// Simbody contact on a body that follows a plate point: a sphere on a
// follower at the tip of a clamped strip (L = 1 m, EI = 100 N m², 1 kg/m,
// 8 modes, modal damping ratio 1) and a half-space on Ground
// (CompliantContactSubsystem, Hertz contact). The strip settles under
// gravity with its tip resting on the half-space; checked against what does
// not come from the contact code: Hertz's law for the penetration the
// follower's deformed location gives, the plate's own statics with a point
// support at the point and height where the contact holds the tip
// (solveStaticEquilibrium), and the clamped beam whose tip is held there.
TEST(PlatePointFrame, ContactOnAFollowerCarriesTheStaticReaction) {
    Strip strip;
    strip.EI = 100;
    strip.functions = 12;
    const auto model = strip.model();
    const double g = 9.81, L = strip.L, yTip = 0.5 * strip.chord;
    const double r = 0.01;          // sphere radius [m]
    const double E = 2e7, c = 2.0;  // contact stiffness [Pa], dissipation [s/m]
    const MassProperties fitting(0.01, Vec3(0), Inertia(1e-7));  // the follower's 10 g
    ClampedStrip cs(strip, model, options(Fidelity::Linear, 8, 1.0));
    Force::UniformGravity(cs.forces, cs.matter, Vec3(0, 0, -g));
    // The sphere centred on the plate point, the half-space's surface at
    // z = −r: they touch with the plate undeformed. No friction (Hertz).
    PlatePointFrame tip(*cs.plate, L, yTip, fitting);
    ContactTrackerSubsystem tracker(cs.system);
    CompliantContactSubsystem contact(cs.system, tracker);
    const ContactMaterial material(E, c, 0, 0, 0);
    tip.updBody().updBody().addContactSurface(
        Transform(), ContactSurface(ContactGeometry::Sphere(r), material));
    // The half-space's outward normal is its frame's −x: turned to +z.
    cs.matter.Ground().updBody().addContactSurface(
        Transform(Rotation(Pi / 2, YAxis), Vec3(0, 0, -r)),
        ContactSurface(ContactGeometry::HalfSpace(), material));

    State s = settle(cs.system, 1.5);
    cs.system.realize(s, Stage::Dynamics);
    ASSERT_EQ(contact.getNumContactForces(s), 1);
    // The force on Simbody's surface 2, in Ground (sphere or half-space:
    // the same magnitude).
    const Vec3 force = contact.getContactForce(s, 0).getForceOnSurface2()[1];
    const double R = std::abs(force[2]);
    const double zTip = cs.plate->findPointLocationInGround(s, L, yTip)[2];
    const double depth = -zTip;  // the sphere's bottom at zTip − r, the plane at −r
    const double speed = cs.plate->findPointVelocityInGround(s, L, yTip).norm();
    std::printf("[ contact ] settled: tip at z = %.6e m, contact force %.6f N, speed %.2e m/s\n",
                zTip, R, speed);
    ASSERT_GT(depth, 0);
    EXPECT_LT(speed, 1e-7);  // at rest
    EXPECT_LT(tip.calcPositionError(s), 1e-9);
    EXPECT_NEAR(force[0], 0, 1e-9 * R);  // along the plane's normal only
    EXPECT_NEAR(force[1], 0, 1e-9 * R);

    // (1) Hertz: f = 4/3 √r k^{3/2} δ^{3/2}, the materials combined as
    // k = k1 k2/(k1 + k2) with k_i = E_i^{2/3} (Simbody's compliant contact).
    const double k23 = 0.5 * std::pow(E, 2.0 / 3.0);
    const double hertz = 4.0 / 3.0 * std::sqrt(r) * std::pow(k23, 1.5) * std::pow(depth, 1.5);
    EXPECT_NEAR(R / hertz, 1.0, 1e-6);

    // (2) The plate's own statics with a point support at the tip at the
    // height where the contact holds it, the fitting's weight included.
    double reactionStatic = 0;
    {
        ClampedStrip ps(strip, model, options(Fidelity::Linear, 8));
        Force::UniformGravity(ps.forces, ps.matter, Vec3(0, 0, -g));
        PlatePointFrame fittingOnly(*ps.plate, L, yTip, fitting);
        const PlatePointSupport roller = PlatePointSupport::pointInPlane(
            *ps.plate, L, yTip, ps.matter.Ground(), Vec3(0, 0, 1), zTip);
        State st = ps.system.realizeTopology();
        ps.system.realize(st, Stage::Position);
        ps.system.projectQ(st, 1e-12);
        flexfold::solveStaticEquilibrium(ps.system, st);
        ps.system.realize(st, Stage::Acceleration);
        reactionStatic = roller.findForceOnPlateInGround(st)[2];
        EXPECT_NEAR(ps.plate->findPointLocationInGround(st, L, yTip)[2], zTip, 1e-12);
    }
    EXPECT_NEAR(R / reactionStatic, 1.0, 1e-6) << R << " vs " << reactionStatic;

    // (3) The Euler-Bernoulli beam clamped at x = 0 with its tip held at
    // z_tip, under q = m g and the fitting's weight m_f g at the tip:
    // z_tip = −qL⁴/(8EI) + (R − m_f g) L³/(3EI), so
    // R = 3qL/8 + 3 EI z_tip/L³ + m_f g. Within the truncation error of the
    // cantilever modes (a support's reaction: 8e-5 at 8 modes).
    const double q = strip.m * g, mf = fitting.getMass();
    const double beam = 3 * q * L / 8 + 3 * strip.EI * zTip / (L * L * L) + mf * g;
    EXPECT_NEAR(R / beam, 1.0, 5e-4) << R << " vs beam " << beam;
    // The contact's compliance shows: the reaction is below a rigid
    // support's 3qL/8 + m_f g by 3 EI δ/L³.
    const double rigid = 3 * q * L / 8 + mf * g;
    EXPECT_LT(R, rigid * (1 - 5e-3));
    std::printf("[ contact ] penetration %.4e m; reaction %.6f N: Hertz %.6f, plate statics "
                "with a support at that height %.6f, beam %.6f (rigid support %.6f)\n",
                depth, R, hertz, reactionStatic, beam, rigid);
}
}  // namespace flexfold_test

namespace flexfold_test {

// Supports on a free-floating system: a plate on a free body, its tip held by
// a ball to a second free body and a point of its trailing edge on a plane of
// that body, no gravity, started with arbitrary speeds. The constraint forces
// are internal, so the linear and angular momentum about Ground's origin stay
// at their initial values to the integrator's tolerance; the energy too (no
// damping), and the constraint errors at the constraint tolerance.
TEST(PlatePointSupport, SupportsOnAFreeFloatingSystemConserveMomentumAndEnergy) {
    const auto model = genuinePlate();
    for (Fidelity f : {Fidelity::Linear, Fidelity::Nonlinear}) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        MobilizedBody::Free hub(matter.Ground(), Transform(),
                                Body::Rigid(MassProperties(2.0, Vec3(0.05, 0.1, 0),
                                                           Inertia(0.05, 0.04, 0.06))),
                                Transform());
        FlexiblePlate plate(forces, hub, model, options(f, 4));
        const double xt = model->getPlanform().span_m;
        const double yt = 0.5 * (model->getPlanform().leadingEdgeY(xt) +
                                 model->getPlanform().trailingEdgeY(xt));
        // The second body starts where the tip is: its origin at the tip.
        MobilizedBody::Free other(matter.Ground(), Transform(Vec3(xt, yt, 0)),
                                  Body::Rigid(MassProperties(0.5, Vec3(0.02, 0, 0),
                                                             Inertia(0.002, 0.003, 0.004))),
                                  Transform());
        const PlatePointSupport ball = PlatePointSupport::ball(plate, xt, yt, other, Vec3(0));
        const double xe = 0.8 * xt;
        const double ye = model->getPlanform().trailingEdgeY(xe);
        const PlatePointSupport plane =
            PlatePointSupport::pointInPlane(plate, xe, ye, other, Vec3(0, 0, 1), 0);
        State s = system.realizeTopology();
        hub.setUToFitLinearVelocity(s, Vec3(0.1, 0.05, -0.2));
        hub.setUToFitAngularVelocity(s, Vec3(0.3, -0.2, 0.5));
        other.setUToFitLinearVelocity(s, Vec3(0.2, -0.1, 0.3));
        other.setUToFitAngularVelocity(s, Vec3(-0.4, 0.1, 0.2));
        system.realize(s, Stage::Velocity);
        system.project(s, 1e-12);
        system.realize(s, Stage::Velocity);
        const SpatialVec H0 = matter.calcSystemMomentumAboutGroundOrigin(s);
        const double E0 = system.calcEnergy(s);
        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-10);
        integ.setConstraintTolerance(1e-11);
        integ.initialize(s);
        auto size = [](const SpatialVec& v) { return std::sqrt(v[0].normSqr() + v[1].normSqr()); };
        double worstH = 0, worstE = 0, worstC = 0;
        const double scaleH = size(H0);
        for (int k = 1; k <= 40; ++k) {
            integ.stepTo(0.025 * k);
            const State& sk = integ.getState();
            system.realize(sk, Stage::Velocity);
            worstH = std::max(worstH, size(matter.calcSystemMomentumAboutGroundOrigin(sk) - H0));
            worstE = std::max(worstE, std::abs(system.calcEnergy(sk) - E0));
            worstC = std::max({worstC, ball.calcPositionError(sk), plane.calcPositionError(sk)});
        }
        std::printf("[ free-floating supports ] %-9s: |H - H0| %.2e of %.3f, |E - E0| %.2e J of "
                    "%.4f J, largest support error %.2e m\n",
                    toString(f), worstH, scaleH, worstE, E0, worstC);
        EXPECT_LT(worstH, 1e-8 * scaleH) << toString(f);
        EXPECT_LT(worstE, 1e-8 * E0) << toString(f);
        EXPECT_LT(worstC, 1e-10) << toString(f);
    }
}

}  // namespace flexfold_test
