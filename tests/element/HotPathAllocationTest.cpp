// The plate's custom Simbody elements evaluate without heap allocation per
// call. This test program counts every heap allocation: it replaces
// the global operator new, and it interposes malloc, calloc, realloc and the
// aligned allocators (Eigen allocates with malloc, not new) over glibc's
// __libc_* entry points; the executable's definitions also serve the shared
// libraries (Simbody, the flexfold libraries). Under AddressSanitizer, whose
// runtime owns malloc, only operator new is counted (the test says so).
// Each callback Simbody calls on the hot path is called directly, through
// the Implementation objects the Simbody handles own, with its argument
// arrays allocated beforehand, and the counts must stay 0. The direct calls
// are checked against what Simbody itself computed in the same state, so
// they are the real calls with real arguments; positive controls show that
// the counters see a new, an Eigen dynamic temporary and Simbody's own
// allocations.
#include "element/internal/PlateElements.h"
#include "element/internal/PlatePointLoad.h"
#include "element/internal/PlatePointConstraints.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlatePointFrame.h"
#include "flexfold/element/PlatePointSupport.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include <malloc.h>

#if defined(__SANITIZE_ADDRESS__)
#define FLEXFOLD_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLEXFOLD_COUNT_MALLOC 0
#endif
#endif
#ifndef FLEXFOLD_COUNT_MALLOC
#define FLEXFOLD_COUNT_MALLOC 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};     // operator new calls
std::atomic<long> g_mallocs{0};  // malloc-family calls (operator new's included)

inline void countIf(std::atomic<long>& counter) {
    if (g_counting.load(std::memory_order_relaxed)) counter.fetch_add(1, std::memory_order_relaxed);
}

void* countedNew(std::size_t n) {
    countIf(g_news);
    return std::malloc(n ? n : 1);
}
}  // namespace

#if FLEXFOLD_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) noexcept {
    countIf(g_mallocs);
    return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
    countIf(g_mallocs);
    return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
    countIf(g_mallocs);
    return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
    countIf(g_mallocs);
    return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
    countIf(g_mallocs);
    return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
    if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
    countIf(g_mallocs);
    void* p = __libc_memalign(alignment, n);
    if (!p) return ENOMEM;
    *out = p;
    return 0;
}
}  // extern "C"
#endif

void* operator new(std::size_t n) {
    if (void* p = countedNew(n)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    if (void* p = countedNew(n)) return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    return countedNew(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
    return countedNew(n);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}

namespace {

using namespace SimTK;
using flexfold::internal::PlateElasticForce;
using flexfold::internal::PlateForeshorteningConstraint;
using flexfold::internal::PlateLoadForce;
using flexfold::internal::PlatePointLoadForce;
using flexfold::internal::PlatePointSpringForce;

/** Heap allocations made while f runs: operator new calls, and malloc-family
 * calls (operator new's among them; -1 when they cannot be counted). */
struct Allocations {
    long news = 0, mallocs = 0;
    long total() const { return news + (mallocs > 0 ? mallocs : 0); }
};
template <class F>
Allocations allocationsDuring(F&& f) {
    g_news = 0;
    g_mallocs = 0;
    g_counting = true;
    f();
    g_counting = false;
    return {g_news.load(), FLEXFOLD_COUNT_MALLOC ? g_mallocs.load() : -1};
}

void reportMallocCounting() {
    if (!FLEXFOLD_COUNT_MALLOC)
        std::printf(
            "HotPathAllocation: built with AddressSanitizer, whose runtime owns malloc: only "
            "operator new is counted here (the normal build counts malloc too)\n");
}

// The handles' getImplementation() is protected; a pointer to it formed in a
// derived class has the base's member type and can be applied to any handle.
struct ForcePeek : Force::Custom {
    static const Force::Custom::Implementation& impl(const Force::Custom& f) {
        const Force::Custom::Implementation& (Force::Custom::*get)() const =
            &ForcePeek::getImplementation;
        return (f.*get)();
    }
};
struct ConstraintPeek : Constraint::Custom {
    static const Constraint::Custom::Implementation& impl(const Constraint::Custom& c) {
        const Constraint::Custom::Implementation& (Constraint::Custom::*get)() const =
            &ConstraintPeek::getImplementation;
        return (c.*get)();
    }
};

/** A damped nonlinear plate with the membrane quartic, a modal and a point
 * load, a state-dependent point load (force, moment and potential energy)
 * and a spring-damper to Ground, on a swinging hinge, in a generic moving
 * and deformed state. */
struct Fixture {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin hinge;
    std::unique_ptr<flexfold::FlexiblePlate> plate;
    State s;
    static constexpr int kModes = 6;

    Fixture() {
        flexfold::PlateModelOptions mo;
        mo.spanwiseFunctions = 5;
        mo.chordwiseFunctions = 4;
        mo.foreshortening = flexfold::ForeshorteningModel::Membrane;
        auto model = std::make_shared<const flexfold::PlateModel>(
            flexfold::Planform::rectangle(0.2, 0.4), flexfold::Material(), mo);
        const Rotation R(UnitVec3(0, 1, 0), ZAxis);
        hinge = MobilizedBody::Pin(matter.Ground(), Transform(R),
                                   Body::Rigid(MassProperties(0.1, Vec3(0), Inertia(1e-3))),
                                   Transform(R));
        Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
        flexfold::FlexiblePlateOptions o;
        o.numModes = kModes;
        o.dampingRatio = {0.02};
        o.membraneEnergy = true;
        plate = std::make_unique<flexfold::FlexiblePlate>(forces, hinge, model, o);
        plate->addModalForce(1, [](double t) { return 0.3 * std::sin(20 * t); });
        plate->addPointForce(0.15, 0.1, Vec3(1, 0, 1) / std::sqrt(2.0), false,
                             [](double t) { return 2 + std::cos(5 * t); });
        // A state-dependent load: a damper on the point's velocity, a
        // moment and an energy from its location (the callback allocates
        // nothing itself).
        plate->addPointLoad(
            0.12, 0.3,
            [](const State&, const flexfold::PlatePointKinematics& k) {
                flexfold::PlatePointLoad l;
                l.force_G = -0.5 * k.v_GP + Vec3(0.1, 0.2, -0.3);
                l.moment_G = 0.01 * k.n_G;
                return l;
            },
            [](const State&, const flexfold::PlatePointKinematics& k) { return 3 * k.p_GP[2]; });
        plate->addPointSpring(0.2, 0.35, matter.Ground(), Vec3(0.3, 0.3, 0.1), 20.0, 0.05, 0.4);
        s = system.realizeTopology();
        system.realize(s, Stage::Model);
        s.updTime() = 0.37;
        hinge.setAngle(s, 0.4);
        hinge.setRate(s, -1.3);
        const double sc = 0.01 * std::sqrt(model->getMass_kg());
        Vector eta(kModes), etaDot(kModes);
        for (int i = 0; i < kModes; ++i) {
            eta[i] = sc * std::cos(1.0 + i);
            etaDot[i] = 30 * sc * std::sin(2.0 + i);
        }
        plate->setModalAmplitudes(s, eta);
        plate->setModalRates(s, etaDot);
        system.realize(s, Stage::Acceleration);
    }
};

TEST(HotPathAllocation, CounterSeesAllocations) {
    std::vector<double>* v = nullptr;
    const Allocations a = allocationsDuring([&] { v = new std::vector<double>(100); });
    delete v;
    EXPECT_GE(a.news, 2);  // the vector object and its buffer
    if (FLEXFOLD_COUNT_MALLOC) EXPECT_GE(a.mallocs, 2);
}

// Eigen's dynamic temporaries come from malloc (Eigen::internal::
// aligned_malloc), not from operator new: the malloc counter sees them.
TEST(HotPathAllocation, CounterSeesAnEigenDynamicTemporary) {
    reportMallocCounting();
    if (!FLEXFOLD_COUNT_MALLOC) GTEST_SKIP() << "malloc is not counted under AddressSanitizer";
    volatile int size = 40;
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(size, 0.0, 1.0);
    volatile double sink = 0;
    const Allocations a = allocationsDuring([&] {
        const Eigen::VectorXd y = 2.0 * x + x.cwiseAbs2();  // one heap temporary
        sink = y.sum();
    });
    EXPECT_GT(sink, 0.0);
    EXPECT_EQ(a.news, 0);
    EXPECT_GE(a.mallocs, 1);
}

TEST(HotPathAllocation, ForceElementsDoNotAllocate) {
    Fixture fx;
    const State& s = fx.s;
    Vector_<SpatialVec> bodyForces(fx.matter.getNumBodies());
    Vector_<Vec3> particleForces(0);
    Vector mobilityForces(s.getNU());
    int elastic = 0, loads = 0, pointLoads = 0, springs = 0;
    double pointEnergy = 0;  // addPointLoad's energy function was called
    for (ForceIndex i(0); i < fx.forces.getNumForces(); ++i) {
        const Force& f = fx.forces.getForce(i);
        if (!Force::Custom::isInstanceOf(f)) continue;
        const Force::Custom::Implementation& impl = ForcePeek::impl(Force::Custom::downcast(f));
        const bool isElastic = dynamic_cast<const PlateElasticForce*>(&impl) != nullptr;
        const bool isModal = dynamic_cast<const PlateLoadForce*>(&impl) != nullptr;
        const bool isPoint = dynamic_cast<const PlatePointLoadForce*>(&impl) != nullptr;
        const bool isSpring = dynamic_cast<const PlatePointSpringForce*>(&impl) != nullptr;
        const bool isLoad = isModal || isPoint || isSpring;
        ASSERT_TRUE(isElastic || isLoad);
        elastic += isElastic;
        loads += isModal;
        pointLoads += isPoint;
        springs += isSpring;
        bodyForces.setToZero();
        mobilityForces.setToZero();
        double energy = 0;
        const Allocations n = allocationsDuring([&] {
            for (int rep = 0; rep < 10; ++rep) {
                impl.calcForce(s, bodyForces, particleForces, mobilityForces);
                energy += impl.calcPotentialEnergy(s);
            }
        });
        const char* what = isElastic ? "elastic force"
                           : isModal ? "modal load"
                           : isPoint ? "point load"
                                     : "spring-damper";
        EXPECT_EQ(n.news, 0) << what;
        EXPECT_LE(n.mallocs, 0) << what;
        // The calls did real work.
        EXPECT_GT(mobilityForces.normInf(), 0.0) << what;
        if (isElastic || isSpring) EXPECT_GT(energy, 0.0) << what;
        if (isPoint) pointEnergy += energy;
    }
    EXPECT_EQ(elastic, 1);
    EXPECT_EQ(loads, 1);       // addModalForce
    EXPECT_EQ(pointLoads, 2);  // addPointForce and addPointLoad
    EXPECT_EQ(springs, 1);
    EXPECT_NE(pointEnergy, 0.0);
}

TEST(HotPathAllocation, ForeshorteningConstraintDoesNotAllocate) {
    Fixture fx;
    // Violate the constraint a little at position and velocity level, so
    // that Simbody's own errors (compared below) are not all zero.
    for (MobilizedBodyIndex b : fx.plate->getCarrierBodies()) {
        const MobilizedBody& mb = fx.matter.getMobilizedBody(b);
        if (!MobilizedBody::Translation::isInstanceOf(mb)) continue;
        mb.setOneQ(fx.s, MobilizerQIndex(0), mb.getOneQ(fx.s, MobilizerQIndex(0)) + 1e-4);
        mb.setOneU(fx.s, MobilizerUIndex(1), mb.getOneU(fx.s, MobilizerUIndex(1)) - 1e-3);
        break;
    }
    fx.system.realize(fx.s, Stage::Acceleration);
    const State& s = fx.s;
    ASSERT_EQ(fx.matter.getNumConstraints(), 1);
    const Constraint& c = fx.matter.getConstraint(ConstraintIndex(0));
    ASSERT_TRUE(Constraint::Custom::isInstanceOf(c));
    const auto* impl = dynamic_cast<const PlateForeshorteningConstraint*>(
        &ConstraintPeek::impl(Constraint::Custom::downcast(c)));
    ASSERT_NE(impl, nullptr);

    // Constrained bodies: F, then the carriers; their motion relative to F.
    const MobilizedBody& F = fx.hinge;
    std::vector<MobilizedBodyIndex> bodies{F.getMobilizedBodyIndex()};
    for (MobilizedBodyIndex b : fx.plate->getCarrierBodies()) bodies.push_back(b);
    const int nb = int(bodies.size());
    Array_<Transform, ConstrainedBodyIndex> X_AB(nb);
    Array_<SpatialVec, ConstrainedBodyIndex> V_AB(nb), A_AB(nb);
    for (int k = 0; k < nb; ++k) {
        const MobilizedBody& B = fx.matter.getMobilizedBody(bodies[k]);
        X_AB[ConstrainedBodyIndex(k)] = B.findBodyTransformInAnotherBody(s, F);
        V_AB[ConstrainedBodyIndex(k)] = B.findBodyVelocityInAnotherBody(s, F);
        A_AB[ConstrainedBodyIndex(k)] = B.findBodyAccelerationInAnotherBody(s, F);
    }
    int m = 0, mv = 0, ma = 0;
    c.getNumConstraintEquationsInUse(s, m, mv, ma);
    ASSERT_EQ(m, 6);
    ASSERT_EQ(mv + ma, 0);
    Array_<Real, ConstrainedQIndex> noQ;
    Array_<Real> perr(m), pverr(m), paerr(m), lambda(m, 0.0);
    Array_<SpatialVec, ConstrainedBodyIndex> F_A(nb, SpatialVec(Vec3(0), Vec3(0)));
    for (int i = 0; i < m; ++i) lambda[i] = 0.1 * (i + 1);

    const Allocations n = allocationsDuring([&] {
        for (int rep = 0; rep < 10; ++rep) {
            impl->calcPositionErrors(s, X_AB, noQ, perr);
            impl->calcPositionDotErrors(s, V_AB, noQ, pverr);
            impl->calcPositionDotDotErrors(s, A_AB, noQ, paerr);
            impl->addInPositionConstraintForces(s, lambda, F_A, noQ);
        }
    });
    EXPECT_EQ(n.news, 0);
    EXPECT_LE(n.mallocs, 0);

    // The counter sees allocations made inside shared libraries: Simbody's
    // own constrained realize(Acceleration) allocates (its G M^-1 G^T
    // temporaries and QTZ factorization).
    State s2 = s;
    fx.hinge.setRate(s2, fx.hinge.getRate(s2) + 1e-9);
    const Allocations simbody =
        allocationsDuring([&] { fx.system.realize(s2, Stage::Acceleration); });
    EXPECT_GT(simbody.news, 0);
    if (FLEXFOLD_COUNT_MALLOC) EXPECT_GE(simbody.mallocs, simbody.news);

    // They are the calls Simbody makes: the errors equal Simbody's own
    // (position and velocity errors as violated above; acceleration errors
    // ~0, since Simbody solved for accelerations that satisfy them).
    const Vector pe = c.getPositionErrorsAsVector(s);
    const Vector ve = c.getVelocityErrorsAsVector(s);
    const Vector ae = c.getAccelerationErrorsAsVector(s);
    EXPECT_GT(pe.normInf(), 0.5e-4);
    EXPECT_GT(ve.normInf(), 0.5e-3);
    for (int i = 0; i < m; ++i) {
        EXPECT_NEAR(perr[i], pe[i], 1e-13) << i;
        EXPECT_NEAR(pverr[i], ve[i], 1e-11) << i;
        EXPECT_NEAR(paerr[i], ae[i], 1e-8) << i;
        EXPECT_NEAR(paerr[i], 0.0, 1e-8) << i;
    }
    // Ten applications of G^T lambda: equal and opposite forces, so zero net force.
    Vec3 net(0);
    for (int k = 0; k < nb; ++k) net += F_A[ConstrainedBodyIndex(k)][1];
    EXPECT_GT(F_A[ConstrainedBodyIndex(1)].norm(), 0.0);
    EXPECT_LT(net.norm(), 1e-12);
}

// Calls one point constraint's callbacks directly, with the arguments
// Simbody would pass (bodies relative to the constraint's ancestor),
// counting allocations, and checks them against Simbody's own errors.
template <class Impl>
void expectPointConstraintDoesNotAllocate(const Constraint* c, const State& s) {
    const auto* impl =
        dynamic_cast<const Impl*>(&ConstraintPeek::impl(Constraint::Custom::downcast(*c)));
    ASSERT_NE(impl, nullptr);
    const MobilizedBody& A = c->getAncestorMobilizedBody();
    const int nb = c->getNumConstrainedBodies();
    Array_<Transform, ConstrainedBodyIndex> X_AB(nb);
    Array_<SpatialVec, ConstrainedBodyIndex> V_AB(nb), A_AB(nb);
    for (ConstrainedBodyIndex k(0); k < nb; ++k) {
        const MobilizedBody& B = c->getMobilizedBodyFromConstrainedBody(k);
        X_AB[k] = B.findBodyTransformInAnotherBody(s, A);
        V_AB[k] = B.findBodyVelocityInAnotherBody(s, A);
        A_AB[k] = B.findBodyAccelerationInAnotherBody(s, A);
    }
    int m = 0, mv = 0, ma = 0;
    c->getNumConstraintEquationsInUse(s, m, mv, ma);
    Array_<Real, ConstrainedQIndex> noQ;
    Array_<Real> perr(m), pverr(m), paerr(m), lambda(m, 0.0);
    Array_<SpatialVec, ConstrainedBodyIndex> F_A(nb, SpatialVec(Vec3(0), Vec3(0)));
    for (int i = 0; i < m; ++i) lambda[i] = 0.1 * (i + 1);
    const Allocations n = allocationsDuring([&] {
        for (int rep = 0; rep < 10; ++rep) {
            impl->calcPositionErrors(s, X_AB, noQ, perr);
            impl->calcPositionDotErrors(s, V_AB, noQ, pverr);
            impl->calcPositionDotDotErrors(s, A_AB, noQ, paerr);
            impl->addInPositionConstraintForces(s, lambda, F_A, noQ);
        }
    });
    EXPECT_EQ(n.news, 0) << m << " equations";
    EXPECT_LE(n.mallocs, 0) << m << " equations";
    const Vector pe = c->getPositionErrorsAsVector(s);
    const Vector ve = c->getVelocityErrorsAsVector(s);
    const Vector ae = c->getAccelerationErrorsAsVector(s);
    for (int i = 0; i < m; ++i) {
        EXPECT_NEAR(perr[i], pe[i], 1e-13) << i;
        EXPECT_NEAR(pverr[i], ve[i], 1e-11) << i;
        EXPECT_NEAR(paerr[i], ae[i], 1e-8) << i;
    }
    EXPECT_GT(F_A[ConstrainedBodyIndex(0)].norm(), 0.0);
}

// The point supports' and the follower's constraints (PlatePointSupport,
// PlatePointFrame) on a hinged nonlinear plate: a ball to Ground, a
// point in plane on the hinge body and a follower body, each called
// directly with the arguments Simbody would pass (bodies relative to the
// constraint's ancestor) and checked against Simbody's own errors.
TEST(HotPathAllocation, PlatePointConstraintsDoNotAllocate) {
    flexfold::PlateModelOptions mo;
    mo.spanwiseFunctions = 5;
    mo.chordwiseFunctions = 4;
    auto model = std::make_shared<const flexfold::PlateModel>(
        flexfold::Planform::rectangle(0.2, 0.4), flexfold::Material(), mo);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    const Rotation R(UnitVec3(0, 1, 0), ZAxis);
    MobilizedBody::Pin hinge(matter.Ground(), Transform(R),
                             Body::Rigid(MassProperties(0.1, Vec3(0), Inertia(1e-3))),
                             Transform(R));
    flexfold::FlexiblePlateOptions o;
    o.numModes = 6;
    flexfold::FlexiblePlate plate(forces, hinge, model, o);
    const flexfold::PlatePointSupport ball =
        flexfold::PlatePointSupport::ball(plate, 0.2, 0.1, matter.Ground(), Vec3(0.2, 0.1, 0));
    const flexfold::PlatePointSupport roller =
        flexfold::PlatePointSupport::pointInPlane(plate, 0.2, 0.3, hinge, Vec3(0, 0, 1), 0);
    flexfold::PlatePointFrame follower(plate, 0.15, 0.2,
                                       MassProperties(0.01, Vec3(0), UnitInertia(1e-4)));
    State s = system.realizeTopology();
    system.realize(s, Stage::Model);
    hinge.setAngle(s, 0.2);
    hinge.setRate(s, -0.7);
    const double sc = 0.01 * std::sqrt(model->getMass_kg());
    Vector eta(6), etaDot(6);
    for (int i = 0; i < 6; ++i) {
        eta[i] = sc * std::cos(1.0 + i);
        etaDot[i] = 30 * sc * std::sin(2.0 + i);
    }
    plate.setModalAmplitudes(s, eta);
    plate.setModalRates(s, etaDot);
    system.realize(s, Stage::Acceleration);
    expectPointConstraintDoesNotAllocate<flexfold::internal::PlatePointLocationConstraint>(
        &ball.getConstraint(), s);
    expectPointConstraintDoesNotAllocate<flexfold::internal::PlatePointLocationConstraint>(
        &roller.getConstraint(), s);
    expectPointConstraintDoesNotAllocate<flexfold::internal::PlateFrameConstraint>(
        &follower.getConstraint(), s);
}

}  // namespace
