// Every integration method carries the whole State from step to step: discrete
// variables an event handler updates (Simbody's sample-and-hold idiom), a
// discrete parameter changed mid-run, a force disabled mid-run (an Instance-
// stage change), and the auto-update discrete variables of Simbody's own
// Measures (Maximum, Delay). References: the exact piecewise solutions of the
// sampled and switched oscillators, the closed-form maximum speed, and
// RK-Merson at a tight accuracy for the delayed feedback.
#include "flexfold/integration/GeneralizedAlphaStepper.h"
#include "flexfold/integration/SystemStepper.h"

#include "SimTKsimbody.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace flexfold_test {
using namespace SimTK;
using flexfold::IntegrationOptions;
using flexfold::SystemStepper;
using testing::HasSubstr;

namespace {

constexpr double kMass = 2.0, kSpring = 50.0;

// A mass on a slider with a spring k x, plus a force of its own reading a
// discrete variable of the force subsystem: -gain * value.
class HeldForce : public Force::Custom::Implementation {
public:
    HeldForce(const MobilizedBody::Slider& s, const GeneralForceSubsystem& f,
              DiscreteVariableIndex& ix, Stage invalidates, double initial)
        : slider_(s), forces_(f), ix_(ix), invalidates_(invalidates), initial_(initial) {}
    void realizeTopology(State& s) const override {
        ix_ = forces_.allocateDiscreteVariable(s, invalidates_, new Value<double>(initial_));
    }
    double value(const State& s) const {
        return Value<double>::downcast(forces_.getDiscreteVariable(s, ix_)).get();
    }
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                   Vector& mobilityForces) const override {
        slider_.applyOneMobilityForce(s, 0, -gain * value(s), mobilityForces);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }
    double gain = 0;

private:
    MobilizedBody::Slider slider_;
    const GeneralForceSubsystem& forces_;
    DiscreteVariableIndex& ix_;
    Stage invalidates_;
    double initial_;
};

void setHeld(const GeneralForceSubsystem& forces, DiscreteVariableIndex ix, State& s, double v) {
    Value<double>::updDowncast(forces.updDiscreteVariable(s, ix)) = v;
}

// A mass kMass on a slider with a spring kSpring to Ground.
struct SpringSlider {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter{sys};
    GeneralForceSubsystem forces{sys};
    MobilizedBody::Slider slider{matter.Ground(), Transform(),
                                 Body::Rigid(MassProperties(kMass, Vec3(0), Inertia(1))),
                                 Transform()};
    SpringSlider() { Force::MobilityLinearSpring(forces, slider, MobilizerQIndex(0), kSpring, 0); }
};

struct HeldModel : SpringSlider {
    DiscreteVariableIndex ix;
    HeldForce* held = nullptr;
    HeldModel(double gain, Stage invalidates, double initial) {
        held = new HeldForce(slider, forces, ix, invalidates, initial);
        held->gain = gain;
        Force::Custom(forces, held);
    }
};

// Samples the slider's position into the held variable every `period` s.
class Sampler : public PeriodicEventHandler {
public:
    Sampler(double period, const HeldModel& m) : PeriodicEventHandler(period), m_(m) {}
    void handleEvent(State& s, Real, bool&) const override {
        m_.sys.realize(s, Stage::Position);
        setHeld(m_.forces, m_.ix, s, m_.slider.getQ(s));
    }

private:
    const HeldModel& m_;
};

// Sets the held variable to `value` once, at time `when`.
class SetOnce : public ScheduledEventHandler {
public:
    SetOnce(double when, const HeldModel& m, double value) : when_(when), m_(m), value_(value) {}
    Real getNextEventTime(const State& s, bool) const override {
        return s.getTime() < when_ ? when_ : Infinity;
    }
    void handleEvent(State& s, Real, bool&) const override { setHeld(m_.forces, m_.ix, s, value_); }

private:
    double when_;
    const HeldModel& m_;
    double value_;
};

// m x'' + k x = f (constant) over tau from (x0, v0).
void oscillate(double f, double tau, double& x, double& v) {
    const double w = std::sqrt(kSpring / kMass), xp = f / kSpring;
    const double x1 = xp + (x - xp) * std::cos(w * tau) + v / w * std::sin(w * tau);
    const double v1 = -(x - xp) * w * std::sin(w * tau) + v * std::cos(w * tau);
    x = x1;
    v = v1;
}

// The slider's q (derivative order 0 of `which` = 0) or u (which = 1), as a
// Measure (Simbody 3.7 has none for a mobilizer's coordinates).
class SliderMeasure : public Measure_<Real>::Implementation {
public:
    SliderMeasure(const MobilizedBody& b, int which) : Implementation(0), b_(b), which_(which) {}
    const Real& getUncachedValueVirtual(const State& s, int) const override {
        return which_ == 0 ? s.getQ()[b_.getFirstQIndex(s)] : s.getU()[b_.getFirstUIndex(s)];
    }
    Implementation* cloneVirtual() const override { return new SliderMeasure(*this); }
    Stage getDependsOnStageVirtual(int) const override {
        return which_ == 0 ? Stage::Position : Stage::Velocity;
    }
    int getNumTimeDerivativesVirtual() const override { return 0; }

private:
    MobilizedBody b_;
    int which_;
};

class SliderMeasureHandle : public Measure {
public:
    SliderMeasureHandle(Subsystem& sub, const MobilizedBody& b, int which)
        : Measure(sub, new SliderMeasure(b, which), SetHandle()) {}
};

Measure sliderMeasure(Subsystem& sub, const MobilizedBody& b, int which) {
    return SliderMeasureHandle(sub, b, which);
}

// Every method, at its accuracy for this test.
std::vector<IntegrationOptions> everyMethod(double accuracy) {
    std::vector<IntegrationOptions> all;
    for (const std::string& name : flexfold::integrationMethodNames()) {
        IntegrationOptions o = IntegrationOptions::forMethod(name);
        o.accuracy = accuracy;
        all.push_back(o);
    }
    return all;
}

void run(SystemStepper& st, const State& s, double tEnd) {
    st.initialize(s);
    while (st.getTime() < tEnd * (1 - 1e-12) && !st.isSimulationOver()) st.stepTo(tEnd);
}

}  // namespace

TEST(StepperDiscreteState, SampleAndHoldControllerMatchesTheExactSampledSolution) {
    // m x'' + k x = -g x(t_k) on [t_k, t_k + T): the force is constant between
    // samples, so the exact solution is a chain of oscillator arcs.
    const double gain = 80.0, T = 0.01, tEnd = 1.005, x0 = 0.1;
    double xe = x0, ve = 0, held = x0;
    for (int k = 0; k < 100; ++k) {
        held = xe;  // the handler at t_k = k T samples x(t_k)
        oscillate(-gain * held, T, xe, ve);
    }
    held = xe;  // the sample at t = 1 s, held to the end
    oscillate(-gain * held, tEnd - 1.0, xe, ve);
    // Without the sample-and-hold (the held value continuous) the answer would
    // differ by far more than the tolerance below:
    const double xc = x0 * std::cos(std::sqrt((kSpring + gain) / kMass) * tEnd);
    ASSERT_GT(std::abs(xe - xc), 1e-3);
    for (const IntegrationOptions& o : everyMethod(1e-8)) {
        HeldModel m(gain, Stage::Dynamics, x0);
        m.sys.addEventHandler(new Sampler(T, m));
        State s = m.sys.realizeTopology();
        m.slider.setQ(s, x0);
        SystemStepper st(m.sys, o);
        run(st, s, tEnd);
        EXPECT_NEAR(st.getTime(), tEnd, 1e-12) << o.method;
        EXPECT_NEAR(m.slider.getQ(st.getState()), xe, 2e-5) << o.method;
        EXPECT_NEAR(m.slider.getU(st.getState()), ve, 2e-4) << o.method;
        // The state handed back holds the last sample, x(1 s).
        EXPECT_NEAR(m.held->value(st.getState()), held, 2e-5) << o.method;
    }
}

TEST(StepperDiscreteState, AParameterChangedMidRunStaysChanged) {
    // A constant force -g * p with p = 0 until t = 0.5 s, then 1 (Dynamics
    // stage) or p changing an Instance-stage variable: the exact solution is
    // two oscillator arcs.
    const double gain = 3.0, tSwitch = 0.5, tEnd = 1.3, x0 = 0.1;
    double xe = x0, ve = 0;
    oscillate(0, tSwitch, xe, ve);
    oscillate(-gain, tEnd - tSwitch, xe, ve);
    for (Stage invalidates : {Stage::Dynamics, Stage::Instance}) {
        for (const IntegrationOptions& o : everyMethod(1e-8)) {
            HeldModel m(gain, invalidates, 0.0);
            m.sys.addEventHandler(new SetOnce(tSwitch, m, 1.0));
            State s = m.sys.realizeTopology();
            m.slider.setQ(s, x0);
            SystemStepper st(m.sys, o);
            run(st, s, tEnd);
            const std::string what = o.method + " " + invalidates.getName();
            EXPECT_NEAR(m.held->value(st.getState()), 1.0, 0) << what;
            EXPECT_NEAR(m.slider.getQ(st.getState()), xe, 2e-5) << what;
            EXPECT_NEAR(m.slider.getU(st.getState()), ve, 2e-4) << what;
        }
    }
}

TEST(StepperDiscreteState, AForceDisabledByAnEventHandlerStaysDisabled) {
    // Force::disable is an Instance-stage discrete variable of the force
    // subsystem: a damper switched off at t = 0.4 s leaves a free oscillation.
    class Disable : public ScheduledEventHandler {
    public:
        Disable(const Force& f) : f_(f) {}
        Real getNextEventTime(const State& s, bool) const override {
            return s.getTime() < 0.4 ? 0.4 : Infinity;
        }
        void handleEvent(State& s, Real, bool&) const override { f_.disable(s); }

    private:
        Force f_;
    };
    const double c = 4.0, x0 = 0.1, tEnd = 1.5;
    // Exact: damped arc to 0.4 s (closed form), then undamped.
    const double w0 = std::sqrt(kSpring / kMass), zeta = c / (2 * std::sqrt(kSpring * kMass));
    const double wd = w0 * std::sqrt(1 - zeta * zeta), t1 = 0.4;
    const double e = std::exp(-zeta * w0 * t1);
    double xe = x0 * e * (std::cos(wd * t1) + zeta * w0 / wd * std::sin(wd * t1));
    double ve = -x0 * e * (w0 * w0 / wd) * std::sin(wd * t1);
    oscillate(0, tEnd - t1, xe, ve);
    for (const IntegrationOptions& o : everyMethod(1e-8)) {
        SpringSlider model;
        MultibodySystem& sys = model.sys;
        SimbodyMatterSubsystem& matter = model.matter;
        GeneralForceSubsystem& forces = model.forces;
        const MobilizedBody::Slider& sl = model.slider;
        Force::MobilityLinearDamper damper(forces, sl, MobilizerUIndex(0), c);
        sys.addEventHandler(new Disable(damper));
        State s = sys.realizeTopology();
        sl.setQ(s, x0);
        SystemStepper st(sys, o);
        run(st, s, tEnd);
        EXPECT_TRUE(damper.isDisabled(st.getState())) << o.method;
        EXPECT_NEAR(sl.getQ(st.getState()), xe, 2e-5) << o.method;
        EXPECT_NEAR(sl.getU(st.getState()), ve, 2e-4) << o.method;
    }
}

TEST(StepperDiscreteState, AutoUpdateMeasuresAreUpdatedEveryStep) {
    // Measure::Maximum of the speed |v| (an auto-update discrete variable):
    // for x(0) = x0, v(0) = 0 the largest speed of the free oscillation is
    // x0 w, reached at the first quarter period.
    const double x0 = 0.1, tEnd = 1.0, w = std::sqrt(kSpring / kMass);
    for (IntegrationOptions o : everyMethod(1e-8)) {
        SpringSlider model;
        MultibodySystem& sys = model.sys;
        SimbodyMatterSubsystem& matter = model.matter;
        GeneralForceSubsystem& forces = model.forces;
        const MobilizedBody::Slider& sl = model.slider;
        const Measure speed = sliderMeasure(matter, sl, 1);
        Measure::MaxAbs peak(matter, speed);
        State s = sys.realizeTopology();
        sl.setQ(s, x0);
        o.maxStep_s = 1e-2;  // a Measure::Extreme sees the step ends only
        SystemStepper st(sys, o);
        if (o.method == "cpodes") {
            // It would give 0.4795 (4 % low) without a word: refused by name.
            try {
                st.initialize(s);
                ADD_FAILURE() << "cpodes accepted an auto-update discrete variable";
            } catch (const std::invalid_argument& e) {
                EXPECT_THAT(e.what(), HasSubstr("'cpodes' cannot integrate this System"));
                EXPECT_THAT(e.what(), HasSubstr("2 auto-update discrete variable"));
            }
            continue;
        }
        run(st, s, tEnd);
        // Peaks are seen at step ends only; the steps here are short.
        EXPECT_NEAR(std::abs(peak.getValue(st.getState())), x0 * w, 2e-3 * x0 * w) << o.method;
    }
}

TEST(StepperDiscreteState, DelayedFeedbackAgreesWithRungeKuttaMerson) {
    // m x'' + k x = -g x(t - tau): Measure::Delay keeps its history in an
    // auto-update discrete variable. Reference: RK-Merson at 1e-10.
    const double gain = 30.0, tau = 0.05, x0 = 0.1, tEnd = 2.0;
    auto finalX = [&](IntegrationOptions o) {
        SpringSlider model;
        MultibodySystem& sys = model.sys;
        SimbodyMatterSubsystem& matter = model.matter;
        GeneralForceSubsystem& forces = model.forces;
        const MobilizedBody::Slider& sl = model.slider;
        const Measure x = sliderMeasure(matter, sl, 0);
        Measure::Delay delayed(matter, x, tau);
        Measure::Scale force(matter, -gain, delayed);
        // A constant mobility force whose value is the delayed measure's.
        class DelayForce : public Force::Custom::Implementation {
        public:
            DelayForce(const MobilizedBody::Slider& s, const Measure& f) : s_(s), f_(f) {}
            void calcForce(const State& st, Vector_<SpatialVec>&, Vector_<Vec3>&,
                           Vector& mf) const override {
                s_.applyOneMobilityForce(st, 0, f_.getValue(st), mf);
            }
            Real calcPotentialEnergy(const State&) const override { return 0; }

        private:
            MobilizedBody::Slider s_;
            Measure f_;
        };
        Force::Custom(forces, new DelayForce(sl, force));
        State s = sys.realizeTopology();
        sl.setQ(s, x0);
        o.maxStep_s = 1e-2;  // Measure::Delay keeps the step ends, interpolated linearly
        SystemStepper st(sys, o);
        run(st, s, tEnd);
        return sl.getQ(st.getState());
    };
    IntegrationOptions ref = IntegrationOptions::forMethod("rk-merson");
    ref.accuracy = 1e-10;
    const double xr = finalX(ref);
    // Without the delay (tau = 0) the answer is far from the reference.
    const double wn = std::sqrt((kSpring + gain) / kMass);
    ASSERT_GT(std::abs(xr - x0 * std::cos(wn * tEnd)), 1e-2);
    for (const IntegrationOptions& o : everyMethod(1e-7)) {
        if (o.method == "cpodes") {  // refused (previous test); it gives -0.194 here
            EXPECT_THROW(finalX(o), std::invalid_argument);
            continue;
        }
        // Simbody's Delay interpolates its buffer linearly between step ends:
        // the methods agree to the buffer's accuracy, not the integrators'.
        EXPECT_NEAR(finalX(o), xr, 2e-3 * x0) << o.method;
    }
}

}  // namespace flexfold_test
