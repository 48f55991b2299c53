// GeneralizedAlphaStepper against closed forms (oscillators), conservation
// laws (energy), the scheme's own spectral radius, the constraint tolerance
// and the plate's Ritz frequency.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/integration/GeneralizedAlphaStepper.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

// Kept outside the SimTK using-directive below (it breaks Eigen's templates).
namespace {

// The generalized-alpha recursion for x'' = -omega^2 x (unit mass) as
// (x, v, a)_{n+1} = A (x, v, a)_n, from L y_{n+1} = R y_n:
//   (1 - af) omega^2 x1 + (1 - am) a1 = -af omega^2 x0 - am a0
//   v1 - h g a1 = v0 + h (1 - g) a0
//   x1 - h^2 b a1 = x0 + h v0 + h^2 (1/2 - b) a0
std::vector<std::vector<double>> amplificationMatrix(double omegaH, double h, double am, double af,
                                                     double g, double b) {
    const double w2 = (omegaH / h) * (omegaH / h);
    Eigen::Matrix3d L, R;
    L << (1 - af) * w2, 0, 1 - am, 0, 1, -h * g, 1, 0, -h * h * b;
    R << -af * w2, 0, -am, 0, 1, h * (1 - g), 1, h, h * h * (0.5 - b);
    const Eigen::Matrix3d A = L.inverse() * R;
    std::vector<std::vector<double>> out(3, std::vector<double>(3));
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out[size_t(i)][size_t(j)] = A(i, j);
    return out;
}

double spectralRadius(const std::vector<std::vector<double>>& a) {
    Eigen::Matrix3d A;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) A(i, j) = a[size_t(i)][size_t(j)];
    return Eigen::EigenSolver<Eigen::Matrix3d>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::GeneralizedAlphaStepper;
using flexfold::Material;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

namespace {

// m x'' + c x' + k x = 0 on a slider: a mass on a spring (and damper).
struct Oscillator {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter{sys};
    GeneralForceSubsystem forces{sys};
    MobilizedBody::Slider slider;
    double m, k, c;
    Oscillator(double mass, double stiffness, double damping) : m(mass), k(stiffness), c(damping) {
        slider =
            MobilizedBody::Slider(matter.Ground(), Transform(),
                                  Body::Rigid(MassProperties(m, Vec3(0), Inertia(1))), Transform());
        Force::MobilityLinearSpring(forces, slider, MobilizerQIndex(0), k, 0);
        if (c > 0) Force::MobilityLinearDamper(forces, slider, MobilizerUIndex(0), c);
    }
    State start(double x0, double v0) {
        State s = sys.realizeTopology();
        slider.setQ(s, x0);
        slider.setU(s, v0);
        return s;
    }
    // Closed form from x(0) = x0, x'(0) = 0 (underdamped).
    double exact(double x0, double t) const {
        const double w0 = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
        const double wd = w0 * std::sqrt(1 - zeta * zeta);
        return x0 * std::exp(-zeta * w0 * t) *
               (std::cos(wd * t) + zeta * w0 / wd * std::sin(wd * t));
    }
};

double finalError(Oscillator& o, double rho, double h, double T) {
    GeneralizedAlphaStepper st(o.sys);
    st.setSpectralRadius(rho);
    st.setFixedStepSize(h);
    st.setAccuracy(1e-12);
    st.initialize(o.start(0.1, 0));
    st.stepTo(T);
    const State& s = st.getState();
    EXPECT_NEAR(s.getTime(), T, 1e-12);
    return std::abs(s.getQ()[0] - o.exact(0.1, s.getTime()));
}

std::shared_ptr<const PlateModel> narrowPlate() {
    Planform pf = Planform::rectangle(0.5, 0.1);
    Material mat;
    mat.poissonRatio = 0.3;
    mat.thickness_m = 0.002;
    PlateModelOptions opt;
    opt.spanwiseFunctions = 5;
    opt.chordwiseFunctions = 2;
    return std::make_shared<PlateModel>(pf, mat, opt);
}

// Records the time and a value at every report.
class Recorder : public PeriodicEventReporter {
public:
    Recorder(double interval, std::function<double(const State&)> f, std::vector<double>* t,
             std::vector<double>* v)
        : PeriodicEventReporter(interval), f_(std::move(f)), t_(t), v_(v) {}
    void handleEvent(const State& s) const override {
        t_->push_back(s.getTime());
        v_->push_back(f_(s));
    }

private:
    std::function<double(const State&)> f_;
    std::vector<double>*t_, *v_;
};

}  // namespace

TEST(GeneralizedAlpha, SecondOrderConvergenceOnADampedOscillator) {
    // Closed-form damped oscillator (zeta = 0.05); fixed steps h, h/2, h/4:
    // the error at T falls by at least 4 per halving for every rho_inf
    // (measured orders 2.0-2.2; 2.5-2.8 for rho_inf = 0 at these steps).
    Oscillator o(2.0, 50.0, 2 * 0.05 * std::sqrt(50.0 * 2.0));
    for (double rho : {1.0, 0.8, 0.5, 0.0}) {
        const double e1 = finalError(o, rho, 0.02, 5.0);
        const double e2 = finalError(o, rho, 0.01, 5.0);
        const double e3 = finalError(o, rho, 0.005, 5.0);
        const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
        EXPECT_GT(p1, 1.85) << "rho_inf " << rho << " errors " << e1 << " " << e2;
        EXPECT_GT(p2, 1.85) << "rho_inf " << rho << " errors " << e2 << " " << e3;
        EXPECT_LT(p2, 3.0) << "rho_inf " << rho << " errors " << e2 << " " << e3;
        EXPECT_LT(e3, 2e-4) << "rho_inf " << rho;
    }
}

TEST(GeneralizedAlpha, ErrorControlMeetsTheAccuracyAndCostFallsWithIt) {
    // Adaptive steps: the error at T shrinks with the accuracy asked for,
    // and the step count grows about as accuracy^(-1/3) (local order 3).
    Oscillator o(2.0, 50.0, 0.0);
    double lastErr = 1, lastSteps = 0;
    for (double acc : {1e-3, 1e-5, 1e-7}) {
        GeneralizedAlphaStepper st(o.sys);
        st.setAccuracy(acc);
        st.initialize(o.start(0.1, 0));
        st.stepTo(10.0);
        const double err = std::abs(st.getState().getQ()[0] - o.exact(0.1, 10.0));
        EXPECT_LT(err, lastErr * 0.2) << "accuracy " << acc;
        if (lastSteps > 0) {
            const double ratio = st.getNumStepsTaken() / lastSteps;  // expected 100^(1/3) = 4.6
            EXPECT_GT(ratio, 3.0) << "accuracy " << acc;
            EXPECT_LT(ratio, 6.5) << "accuracy " << acc;
        }
        lastErr = err;
        lastSteps = double(st.getNumStepsTaken());
        // Modified Newton on a linear system: one Jacobian, about two
        // evaluations per step.
        EXPECT_EQ(st.getNumJacobianEvaluations(), 1);
        EXPECT_LT(double(st.getNumNewtonIterations()) / st.getNumStepsAttempted(), 2.2);
    }
}

TEST(GeneralizedAlpha, RhoOneConservesEnergyOfAnUndampedLinearSystemToRoundOff) {
    // Two masses, three springs (modes far apart); omega_max h ~ 2: far
    // from resolved, yet the trapezoidal rule keeps the energy exactly.
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Slider a(matter.Ground(), Transform(),
                            Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))), Transform());
    MobilizedBody::Slider b(a, Transform(), Body::Rigid(MassProperties(0.01, Vec3(0), Inertia(1))),
                            Transform());
    Force::MobilityLinearSpring(forces, a, MobilizerQIndex(0), 10.0, 0);
    Force::MobilityLinearSpring(forces, b, MobilizerQIndex(0), 400.0, 0);
    State s = sys.realizeTopology();
    a.setQ(s, 0.1);
    b.setQ(s, 0.01);
    b.setU(s, 0.3);
    sys.realize(s, Stage::Dynamics);
    const double E0 = sys.calcEnergy(s);
    GeneralizedAlphaStepper st(sys);
    st.setSpectralRadius(1.0);
    st.setFixedStepSize(0.01);
    st.setAccuracy(1e-14);
    st.initialize(s);
    double maxRel = 0;
    for (int k = 1; k <= 20; ++k) {
        st.stepTo(k * 1.0);
        sys.realize(st.getState(), Stage::Dynamics);
        maxRel = std::max(maxRel, std::abs(sys.calcEnergy(st.getState()) / E0 - 1));
    }
    EXPECT_LT(maxRel, 1e-12);
    // The same system with numerical dissipation loses energy.
    GeneralizedAlphaStepper damped(sys);
    damped.setSpectralRadius(0.5);
    damped.setFixedStepSize(0.01);
    damped.setAccuracy(1e-14);
    damped.initialize(s);
    damped.stepTo(20.0);
    sys.realize(damped.getState(), Stage::Dynamics);
    EXPECT_LT(sys.calcEnergy(damped.getState()), 0.99 * E0);
}

TEST(GeneralizedAlpha, NonlinearPendulumEnergyDriftIsBounded) {
    // A pendulum swinging to 120 degrees, 30 s (about 13 periods), rho_inf = 1,
    // error-controlled: the energy error stays small and does not grow
    // secularly (second half no worse than twice the first).
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    Force::UniformGravity(forces, matter, Vec3(0, -9.81, 0));
    MobilizedBody::Pin pend(matter.Ground(), Transform(),
                            Body::Rigid(MassProperties(1, Vec3(0), Inertia(1e-3))),
                            Transform(Vec3(0, 1, 0)));
    State s = sys.realizeTopology();
    pend.setQ(s, 2.0 * Pi / 3);
    sys.realize(s, Stage::Dynamics);
    const double E0 = sys.calcEnergy(s);
    const double scale = 9.81 * 1.5;  // energy that moves (m g (1 - cos 120 deg))
    GeneralizedAlphaStepper st(sys);
    st.setSpectralRadius(1.0);
    st.setAccuracy(1e-6);
    st.initialize(s);
    double first = 0, second = 0;
    for (int k = 1; k <= 300; ++k) {
        st.stepTo(k * 0.1);
        sys.realize(st.getState(), Stage::Dynamics);
        const double e = std::abs(sys.calcEnergy(st.getState()) - E0) / scale;
        (k <= 150 ? first : second) = std::max(k <= 150 ? first : second, e);
    }
    EXPECT_LT(std::max(first, second), 1e-3);  // measured 3.3e-4
    EXPECT_LT(second, 2 * first + 1e-9);
}

TEST(GeneralizedAlpha, HighModeDecaysPerStepAsTheSpectralRadiusPredicts) {
    // x'' = -omega^2 x with omega h = 1e4. Theory (Chung & Hulbert): the
    // amplification matrix A of the recursion in (x, v, a), written out here,
    // has spectral radius rho_inf as omega h -> infinity (5e-3 here: the
    // near-triple eigenvalue converges slowly). The stepper's
    // states follow x_n = (A^n)(x0, v0, a0) step by step, so the mode decays
    // per step as the spectral radius says.
    const double w = 1000, h = 10;
    for (double rho : {0.9, 0.6, 0.3, 0.0}) {
        const double am = (2 * rho - 1) / (rho + 1), af = rho / (rho + 1);
        const double g = 0.5 + af - am, b = 0.25 * (g + 0.5) * (g + 0.5);
        std::vector<std::vector<double>> Amat = amplificationMatrix(w * h, h, am, af, g, b);
        EXPECT_NEAR(spectralRadius(Amat), rho, 5e-3) << "rho_inf " << rho;

        Oscillator o(1.0, w * w, 0.0);
        GeneralizedAlphaStepper st(o.sys);
        st.setSpectralRadius(rho);
        st.setFixedStepSize(h);
        // Newton's tolerance is absolute (0.1 x accuracy on the state
        // change); with u' ~ 1e6 a tighter one is below round-off.
        st.setAccuracy(1e-6);
        st.initialize(o.start(1.0, 0));
        std::vector<double> y = {1.0, 0.0, -w * w};
        for (int n = 1; n <= 30; ++n) {
            st.stepTo(n * h);
            std::vector<double> y1(3, 0.0);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) y1[i] += Amat[i][j] * y[j];
            y = y1;
            // To the Newton tolerance (1e-7 of the state change).
            ASSERT_NEAR(st.getState().getQ()[0], y[0], 2e-7) << "rho_inf " << rho << " step " << n;
            ASSERT_NEAR(st.getState().getU()[0] / w, y[1] / w, 2e-7)
                << "rho_inf " << rho << " step " << n;
        }
        // A resolved low mode (omega h = 0.05) keeps its amplitude over ten
        // periods: the numerical dissipation is O((omega h)^3).
        Oscillator low(1.0, 1.0, 0.0);
        GeneralizedAlphaStepper sl(low.sys);
        sl.setSpectralRadius(rho);
        sl.setFixedStepSize(0.05);
        sl.setAccuracy(1e-12);
        sl.initialize(low.start(1.0, 0));
        sl.stepTo(20 * Pi);
        const State& s = sl.getState();
        const double lowAmp = std::hypot(s.getQ()[0], s.getU()[0]);
        EXPECT_LT(1 - lowAmp, 5e-3) << "rho_inf " << rho;   // measured up to 3.9e-3 (rho_inf = 0)
        EXPECT_GE(1 - lowAmp, -1e-9) << "rho_inf " << rho;  // never amplifies
    }
}

TEST(GeneralizedAlpha, ConstraintErrorStaysWithinTheProjectionTolerance) {
    // Nonlinear FlexiblePlate (six holonomic foreshortening equations) on a
    // pin swinging under gravity with a large initial deflection: after every
    // step the constraint errors are within the projection tolerance.
    auto model = narrowPlate();
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
    MobilizedBody::Pin pin(matter.Ground(), Transform(Rotation(Pi / 2, XAxis)),
                           Body::Rigid(MassProperties(0.1, Vec3(0), Inertia(1e-4))),
                           Transform(Rotation(Pi / 2, XAxis)));
    FlexiblePlateOptions o;
    o.fidelity = Fidelity::Nonlinear;
    o.numModes = 4;
    FlexiblePlate plate(forces, pin, model, o);
    State s = sys.realizeTopology();
    sys.realize(s, Stage::Model);
    Vector eta(4, 0.0);
    eta[0] = 0.02;  // tip about 10% of the span
    eta[1] = 0.002;
    plate.setModalAmplitudes(s, eta);
    pin.setU(s, 3.0);
    const double tol = 1e-7;
    GeneralizedAlphaStepper st(sys);
    st.setAccuracy(1e-5);
    st.setConstraintTolerance(tol);
    st.setInternalStepLimit(1);
    st.initialize(s);
    double worst = 0;
    long steps = 0;
    while (st.getTime() < 0.5) {
        st.stepTo(0.5);
        const State& c = st.getState();
        const Vector& qerr = c.getQErr();
        const Vector& uerr = c.getUErr();
        ASSERT_GT(qerr.size(), 0);
        worst = std::max(
            {worst, std::sqrt(~qerr * qerr / qerr.size()), std::sqrt(~uerr * uerr / uerr.size())});
        ++steps;
    }
    EXPECT_LE(worst, tol);
    EXPECT_GT(steps, 10);
    EXPECT_GT(st.getNumProjections(), 0);  // drift happened and was removed
    EXPECT_LT(plate.calcConstraintError(st.getState()), 10 * tol);
}

TEST(GeneralizedAlpha, PlateFreeVibrationAtItsRitzFrequency) {
    // Linear and nonlinear plates clamped to Ground, released from a small
    // first-mode deflection: the period of eta_1 from its zero crossings (at
    // interpolated reports) is the Ritz period to the trapezoidal rule's
    // period error (omega h)^2 / 12 (here 3.3e-4) plus the crossings' error.
    auto model = narrowPlate();
    const double w1 = model->getNaturalFrequency_rad_s(0);
    const double T1 = 2 * Pi / w1;
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        MultibodySystem sys;
        SimbodyMatterSubsystem matter(sys);
        GeneralForceSubsystem forces(sys);
        MobilizedBody::Weld base(matter.Ground(),
                                 Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = 4;
        FlexiblePlate plate(forces, base, model, o);
        std::vector<double> t, v;
        sys.addEventReporter(new Recorder(
            T1 / 64, [&plate](const State& s) { return plate.getModalAmplitudes(s)[0]; }, &t, &v));
        State s = sys.realizeTopology();
        sys.realize(s, Stage::Model);
        Vector eta(4, 0.0);
        eta[0] = 1e-5;
        plate.setModalAmplitudes(s, eta);
        GeneralizedAlphaStepper st(sys);
        st.setSpectralRadius(0.9);
        st.setFixedStepSize(T1 / 100);
        st.setAccuracy(1e-12);
        st.initialize(s);
        st.stepTo(20.25 * T1);
        // Downward zero crossings by linear interpolation between reports.
        std::vector<double> cross;
        for (size_t i = 1; i < v.size(); ++i)
            if (v[i - 1] > 0 && v[i] <= 0)
                cross.push_back(t[i - 1] + (t[i] - t[i - 1]) * v[i - 1] / (v[i - 1] - v[i]));
        ASSERT_GE(cross.size(), 20u);
        const double period = (cross.back() - cross.front()) / double(cross.size() - 1);
        EXPECT_NEAR(period / T1, 1.0, 5e-4) << flexfold::toString(fid);
        EXPECT_GT(period / T1, 1.0)
            << flexfold::toString(fid);  // the trapezoidal rule lengthens periods
    }
}

TEST(GeneralizedAlpha, ReportsAtExactTimesWithOrWithoutInterpolation) {
    // A PeriodicEventReporter every 0.01 s: reported at exactly k 0.01 s, from
    // interpolated states (steps longer than the interval) or, with
    // interpolation off, at the ends of steps shortened to the report times.
    for (bool interp : {true, false}) {
        Oscillator o(2.0, 50.0, 0.0);
        std::vector<double> t, v;
        o.sys.addEventReporter(new Recorder(
            0.01, [&o](const State& s) { return o.slider.getQ(s); }, &t, &v));
        State s = o.start(0.1, 0);
        GeneralizedAlphaStepper st(o.sys);
        st.setAccuracy(1e-5);
        st.setAllowInterpolation(interp);
        st.initialize(s);
        st.stepTo(1.0);
        ASSERT_EQ(t.size(), 101u) << interp;
        double worst = 0;
        for (size_t i = 0; i < t.size(); ++i) {
            EXPECT_NEAR(t[i], 0.01 * double(i), 1e-12);
            worst = std::max(worst, std::abs(v[i] - o.exact(0.1, t[i])));
        }
        EXPECT_LT(worst, 5e-4) << interp;  // 0.5 % of the amplitude
        if (interp)
            EXPECT_LT(st.getNumStepsTaken(), 90);  // fewer steps than reports
        else
            EXPECT_GE(st.getNumStepsTaken(), 100);
    }
}

TEST(GeneralizedAlpha, BadInputsAreRefusedWithTheValue) {
    Oscillator o(1.0, 1.0, 0.0);
    GeneralizedAlphaStepper st(o.sys);
    auto refuses = [](auto f, const std::string& text) {
        try {
            f();
            ADD_FAILURE() << "accepted: " << text;
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr(text));
        }
    };
    refuses([&] { st.setSpectralRadius(1.5); }, "rho_inf = 1.5");
    refuses([&] { st.setSpectralRadius(-0.1); }, "rho_inf = -0.1");
    refuses([&] { st.setSpectralRadius(std::nan("")); }, "rho_inf = nan");
    refuses([&] { st.setFixedStepSize(0); }, "h = 0 s");
    refuses([&] { st.setFixedStepSize(-1e-3); }, "h = -0.001 s");
    refuses([&] { st.setMaximumStepSize(-1); }, "h = -1 s");
    refuses([&] { st.setInitialStepSize(std::numeric_limits<double>::infinity()); }, "h = inf s");
    refuses([&] { st.setAccuracy(std::nan("")); }, "accuracy = nan");
    refuses([&] { st.setAccuracy(0); }, "accuracy = 0");
    refuses([&] { st.setConstraintTolerance(2); }, "constraint tolerance = 2");
    refuses([&] { st.setNewtonTolerance(0); }, "Newton tolerance = 0");
    refuses([&] { st.setMaxNewtonIterations(0); }, "iterations = 0");
    EXPECT_THROW(st.stepTo(1.0), std::logic_error);  // before initialize
    st.initialize(o.start(0.1, 0));
    st.stepTo(0.5);
    refuses([&] { st.stepTo(0.1); }, "stepTo(0.1)");
    EXPECT_NEAR(st.getTime(), 0.5, 1e-15);
}

}  // namespace flexfold_test
