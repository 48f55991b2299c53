// The API traps Simbody users fell into (issue 23, item 4), each refused at
// the call or reported, in every fidelity: a plate made after realizeTopology,
// options a fidelity ignores, index queries before Model stage, and a top
// retained mode that holds explicit methods to tiny steps.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateValidity.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::Material;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

namespace {

std::shared_ptr<const PlateModel> squarePlate(int ns, int nc) {
    Material mat;
    mat.thickness_m = 0.002;
    PlateModelOptions opt;
    opt.spanwiseFunctions = ns;
    opt.chordwiseFunctions = nc;
    return std::make_shared<PlateModel>(Planform::rectangle(0.4, 0.3), mat, opt);
}

struct Host {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter{sys};
    GeneralForceSubsystem forces{sys};
    MobilizedBody::Pin body{matter.Ground(), Transform(),
                            Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))), Transform()};
};

template <class E, class F>
std::string messageOf(F f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "(accepted)";
}

}  // namespace

TEST(FlexiblePlateTraps, APlateMadeAfterRealizeTopologyIsRefusedAtTheCall) {
    const auto model = squarePlate(4, 3);
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        Host h;
        h.sys.realizeTopology();
        FlexiblePlateOptions o;
        o.fidelity = f;
        const std::string m = messageOf<std::logic_error>(
            [&] { FlexiblePlate p(h.forces, h.body, model, o); });
        EXPECT_THAT(m, HasSubstr("topology has already been realized")) << toString(f);
        EXPECT_THAT(m, HasSubstr("before the System's realizeTopology()")) << toString(f);
    }
}

TEST(FlexiblePlateTraps, LoadsAddedAfterRealizeTopologyAndNonUnitDirectionsAreRefused) {
    const auto model = squarePlate(4, 3);
    Host h;
    FlexiblePlateOptions o;
    o.numModes = 4;
    FlexiblePlate p(h.forces, h.body, model, o);
    // (0, 0, 2) used to act as (0, 0, 1) without a word.
    EXPECT_THAT(messageOf<std::invalid_argument>([&] {
                    p.addPointForce(0.2, 0.1, Vec3(0, 0, 2), false, [](double) { return 1.0; });
                }),
                HasSubstr("has length 2.000000; give a unit vector"));
    h.sys.realizeTopology();
    EXPECT_THAT(messageOf<std::logic_error>(
                    [&] { p.addModalForce(0, [](double) { return 1.0; }); }),
                HasSubstr("addModalForce"));
    EXPECT_THAT(messageOf<std::logic_error>([&] {
                    p.addPointForce(0.2, 0.1, Vec3(0, 0, 1), false, [](double) { return 1.0; });
                }),
                HasSubstr("realizeTopology"));
}

TEST(FlexiblePlateTraps, TheValidityMonitorRefusesAStateBelowModel) {
    // It used to answer "valid" for a State realized only to Topology.
    const auto model = squarePlate(4, 3);
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        Host h;
        FlexiblePlateOptions o;
        o.fidelity = f;
        o.numModes = 4;
        FlexiblePlate p(h.forces, h.body, model, o);
        State s = h.sys.realizeTopology();
        const flexfold::PlateValidityMonitor monitor(p);
        State topologyOnly = s;
        topologyOnly.invalidateAll(Stage::Model);
        ASSERT_EQ(topologyOnly.getSystemStage(), Stage::Topology);
        EXPECT_THAT(messageOf<std::logic_error>([&] { monitor.check(topologyOnly); }),
                    HasSubstr("realized only to Topology stage"))
            << toString(f);
        h.sys.realize(s, Stage::Velocity);
        EXPECT_EQ(monitor.check(s).verdict, flexfold::PlateValidityVerdict::Valid) << toString(f);
    }
}

TEST(FlexiblePlateTraps, RigidFidelityTakesNoModesAndRefusesDamping) {
    const auto model = squarePlate(4, 3);
    {
        Host h;
        FlexiblePlateOptions o;
        o.fidelity = Fidelity::Rigid;
        o.numModes = 0;
        FlexiblePlate p(h.forces, h.body, model, o);
        EXPECT_EQ(p.getNumModes(), 0);
        EXPECT_EQ(p.getNumQ(), 0);
        State s = h.sys.realizeTopology();
        h.sys.realize(s, Stage::Position);
        // The rigid lamina carries the whole plate: the System's mass is the
        // host's plus the plate's.
        EXPECT_NEAR(h.matter.calcSystemMass(s), 1 + model->getMass_kg(), 1e-12);
    }
    {
        Host h;
        FlexiblePlateOptions o;
        o.fidelity = Fidelity::Rigid;
        o.dampingRatio = {0.02};
        const std::string m = messageOf<std::invalid_argument>(
            [&] { FlexiblePlate p(h.forces, h.body, model, o); });
        EXPECT_THAT(m, HasSubstr("dampingRatio has 1 value(s)"));
        EXPECT_THAT(m, HasSubstr("rigid fidelity has no modes to damp"));
    }
    for (Fidelity f : {Fidelity::Linear, Fidelity::Nonlinear}) {
        Host h;
        FlexiblePlateOptions o;
        o.fidelity = f;
        o.numModes = 0;
        const std::string m = messageOf<std::invalid_argument>(
            [&] { FlexiblePlate p(h.forces, h.body, model, o); });
        EXPECT_THAT(m, HasSubstr("numModes = 0 is outside the allowed range [1, 12]"));
    }
}

TEST(FlexiblePlateTraps, IndexQueriesNeedModelStageInEveryFidelity) {
    const auto model = squarePlate(4, 3);
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        Host h;
        FlexiblePlateOptions o;
        o.fidelity = f;
        o.numModes = 4;
        FlexiblePlate p(h.forces, h.body, model, o);
        const State empty;
        EXPECT_THAT(messageOf<std::logic_error>([&] { p.getQIndices(empty); }),
                    HasSubstr("getQIndices: the state is not realized to Model stage"))
            << toString(f);
        EXPECT_THAT(messageOf<std::logic_error>([&] { p.getUIndices(empty); }),
                    HasSubstr("getUIndices"))
            << toString(f);
        EXPECT_THAT(messageOf<std::logic_error>([&] { p.ownsQ(empty, QIndex(0)); }),
                    HasSubstr("ownsQ"))
            << toString(f);
        const State s = h.sys.realizeTopology();  // realized to Model
        EXPECT_EQ(int(p.getQIndices(s).size()), p.getNumQ()) << toString(f);
    }
}

TEST(FlexiblePlateTraps, ATopModeFarAboveTheFirstIsReportedWithTheStepItForces) {
    // 50 modes of an 8 x 7 basis: the top one far above the first. The
    // explicit stability limit h = 2.8 / omega_top is computed here from the
    // model's own frequency.
    const auto big = squarePlate(8, 7);
    Host h;
    FlexiblePlateOptions o;
    o.fidelity = Fidelity::Linear;
    o.numModes = 50;
    FlexiblePlate p(h.forces, h.body, big, o);
    ASSERT_EQ(p.getWarnings().size(), 1u);
    const std::string& w = p.getWarnings()[0];
    char top[64], step[64];
    std::snprintf(top, sizeof top, "%.4g Hz", big->getNaturalFrequency_Hz(49));
    std::snprintf(step, sizeof step, "%.3g s", 2.8 / big->getNaturalFrequency_rad_s(49));
    EXPECT_THAT(w, HasSubstr(std::string("the highest of the 50 retained modes is at ") + top));
    EXPECT_THAT(w, HasSubstr(std::string("steps of about ") + step));
    EXPECT_THAT(w, HasSubstr("generalized-alpha"));
    EXPECT_GT(big->getNaturalFrequency_rad_s(49), 100 * big->getNaturalFrequency_rad_s(0));
    // Six modes of the same plate stay within 100x the first: no warning.
    Host h6;
    o.numModes = 6;
    FlexiblePlate p6(h6.forces, h6.body, big, o);
    EXPECT_LT(big->getNaturalFrequency_rad_s(5), 100 * big->getNaturalFrequency_rad_s(0));
    EXPECT_TRUE(p6.getWarnings().empty());
}

TEST(FlexiblePlateTraps, ThinPlateLimitsAreRefusedOutsideAndWarnedNear) {
    // The cases users made: 1e-9 m and 0.5 m (thicker than the chord) on a
    // 0.4 m x 0.3 m plate, and a 0.2 m plate on a 0.3 m span.
    auto make = [](double span, double chord, double h) {
        Material mat;
        mat.thickness_m = h;
        PlateModelOptions opt;
        opt.spanwiseFunctions = 3;
        opt.chordwiseFunctions = 2;
        return std::make_shared<PlateModel>(Planform::rectangle(span, chord), mat, opt);
    };
    EXPECT_THAT(messageOf<std::invalid_argument>([&] { make(0.4, 0.3, 1e-9); }),
                HasSubstr("h / max(a, c) = 2.5e-09"));
    EXPECT_THAT(messageOf<std::invalid_argument>([&] { make(10, 0.3, 0.5); }),
                HasSubstr("thicker than its chord"));
    EXPECT_THAT(messageOf<std::invalid_argument>([&] { make(0.3, 0.8, 0.2); }),
                HasSubstr("h/a = 0.6666666667"));
    EXPECT_THAT(messageOf<std::invalid_argument>([&] { make(0.3, 0.8, 0.2); }),
                HasSubstr("above the thin-plate limit 0.1"));
    // Near the limits: accepted with a warning that FlexiblePlate passes on.
    const auto thick = make(0.3, 0.3, 0.02);  // h/a = h/c = 0.067
    ASSERT_EQ(thick->getWarnings().size(), 1u);
    EXPECT_THAT(thick->getWarnings()[0], HasSubstr("h/a = 0.06666666667"));
    const auto strip = make(0.5, 0.015, 0.002);  // a beam-like strip: h/c = 0.13
    ASSERT_EQ(strip->getWarnings().size(), 1u);
    EXPECT_THAT(strip->getWarnings()[0], HasSubstr("h/c = 0.1333333333"));
    const auto foil = make(0.4, 0.3, 2e-5);
    ASSERT_EQ(foil->getWarnings().size(), 1u);
    EXPECT_THAT(foil->getWarnings()[0], HasSubstr("membrane stretching"));
    EXPECT_TRUE(make(0.4, 0.3, 0.002)->getWarnings().empty());
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear}) {
        Host h;
        FlexiblePlateOptions o;
        o.fidelity = f;
        o.numModes = 4;
        FlexiblePlate p(h.forces, h.body, thick, o);
        ASSERT_FALSE(p.getWarnings().empty()) << toString(f);
        EXPECT_EQ(p.getWarnings()[0], thick->getWarnings()[0]) << toString(f);
    }
}

}  // namespace flexfold_test
