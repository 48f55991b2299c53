// SystemStepper: every integration method advances a closed-form oscillator
// through scheduled reports to the same answer; bad options are refused.
#include "flexfold/integration/SystemStepper.h"

#include "SimTKsimbody.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace flexfold_test {
using namespace SimTK;
using flexfold::IntegrationOptions;
using flexfold::SystemStepper;
using testing::HasSubstr;

namespace {

class CountingReporter : public PeriodicEventReporter {
public:
    CountingReporter(double dt, std::vector<double>* t) : PeriodicEventReporter(dt), t_(t) {}
    void handleEvent(const State& s) const override { t_->push_back(s.getTime()); }

private:
    std::vector<double>* t_;
};

}  // namespace

TEST(SystemStepper, EveryMethodReachesTheClosedFormAndReports) {
    for (const std::string& method : flexfold::integrationMethodNames()) {
        MultibodySystem sys;
        SimbodyMatterSubsystem matter(sys);
        GeneralForceSubsystem forces(sys);
        MobilizedBody::Slider sl(matter.Ground(), Transform(),
                                 Body::Rigid(MassProperties(2, Vec3(0), Inertia(1))), Transform());
        Force::MobilityLinearSpring(forces, sl, MobilizerQIndex(0), 50, 0);
        std::vector<double> reports;
        sys.addEventReporter(new CountingReporter(0.1, &reports));
        State s = sys.realizeTopology();
        sl.setQ(s, 0.1);
        IntegrationOptions o;
        o.method = method;
        o.accuracy = 1e-7;
        SystemStepper st(sys, o);
        st.setInternalStepLimit(50);
        st.initialize(s);
        while (st.getTime() < 2.0 * (1 - 1e-12) && !st.isSimulationOver()) st.stepTo(2.0);
        EXPECT_NEAR(st.getTime(), 2.0, 1e-12) << method;
        EXPECT_NEAR(st.getState().getQ()[0], 0.1 * std::cos(5 * 2.0), 2e-4) << method;
        EXPECT_GT(st.getNumStepsTaken(), 0) << method;
        EXPECT_GT(st.getNumRealizations(), st.getNumStepsTaken()) << method;
        EXPECT_EQ(st.getTerminationReason(), "") << method;
        ASSERT_EQ(reports.size(), 21u) << method;
        for (size_t i = 0; i < reports.size(); ++i)
            EXPECT_NEAR(reports[i], 0.1 * double(i), 1e-10) << method;
    }
}

TEST(SystemStepper, BadOptionsAreRefusedWithTheValue) {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    auto refuses = [&](IntegrationOptions o, const std::string& text) {
        try {
            SystemStepper st(sys, o);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr(text));
        }
    };
    IntegrationOptions o;
    o.method = "euler";
    refuses(o,
            "'euler' is not one of auto, rk-merson, rk3, rk-feldberg, cpodes, verlet, generalized-alpha");
    o = IntegrationOptions();
    o.accuracy = std::nan("");
    refuses(o, "accuracy nan");
    o = IntegrationOptions();
    o.spectralRadius = 1.2;
    refuses(o, "rho_inf = 1.2");
    o = IntegrationOptions();
    o.maxStep_s = -1;
    refuses(o, "maximum step -1 s");
    o = IntegrationOptions();
    o.constraintTolerance = -0.5;
    refuses(o, "constraint tolerance -0.5");
}

}  // namespace flexfold_test
