#include "wing/internal/RunPowers.h"

#include "SimTKcommon/internal/MeasureImplementation.h"

#include <algorithm>

namespace flexfold {
namespace internal {

using namespace SimTK;

Vec3 calcRunPowers(const ScenarioSpec& spec, const FoldingWing& wing,
                   const std::vector<double>& omega_rad_s, const FlexiblePlate::Point* loadPoint,
                   const State& s) {
    const double t = s.getTime();
    const FlexiblePlate& plate = wing.getOuterPlate();
    const double Pact = wing.calcActuatorPower(s);
    const int n = plate.getNumModes();
    Real etad[kMaxPlateModes];
    if (n > 0 && (spec.hasModalLoad || spec.dampingRatio > 0)) plate.getModalRates(s, etad);
    double Pload = 0;
    if (spec.hasModalLoad && spec.modalLoadMode < n)
        Pload += spec.modalLoad(t) * etad[spec.modalLoadMode];
    if (spec.hasPointLoad) {
        const Vec3 dirUnit = spec.pointLoadDirection / spec.pointLoadDirection.norm();
        const Vec3 dir_G =
            spec.pointLoadInGround ? dirUnit : plate.getFrame().getBodyRotation(s) * dirUnit;
        const Vec3 v = loadPoint ? plate.findPointVelocityInGround(s, *loadPoint)
                                 : plate.findPointVelocityInGround(s, spec.pointLoadPoint_m[0],
                                                                   spec.pointLoadPoint_m[1]);
        Pload += spec.pointLoad(t) * (~dir_G * v);
    }
    double D = 0;
    if (spec.dampingRatio > 0) {
        const int m = std::min(n, int(omega_rad_s.size()));
        for (int i = 0; i < m; ++i)
            D += 2 * spec.dampingRatio * omega_rad_s[size_t(i)] * etad[i] * etad[i];
    }
    // The dampers of the [[springs]]: c (ḋ·d/|d|)² (their springs' energy is
    // in System::calcEnergy).
    for (const ScenarioSpring& sp : spec.springs) {
        if (!(sp.damping_N_s_m > 0)) continue;
        const MobilizedBody& b = sp.to == ScenarioBody::Inner
                                     ? wing.getHingeBody(0)
                                     : wing.getHingeBody(0).getMatterSubsystem().getGround();
        const Vec3 dd = b.findStationLocationInGround(s, sp.station_m) -
                        plate.findPointLocationInGround(s, sp.x_m, sp.y_m);
        const double len = dd.norm();
        if (!(len > 0)) continue;
        const Vec3 vd = b.findStationVelocityInGround(s, sp.station_m) -
                        plate.findPointVelocityInGround(s, sp.x_m, sp.y_m);
        const double rate = ~vd * dd / len;
        D += sp.damping_N_s_m * rate * rate;
    }
    return Vec3(Pact, Pload, D);
}

class RunPowerMeasure::Implementation : public Measure_<Vec3>::Implementation {
public:
    Implementation(const ScenarioSpec& spec, const FoldingWing& wing)
        : Measure_<Vec3>::Implementation(Vec3(0), 1), spec_(spec), wing_(wing) {
        const PlateModel& pm = wing.getOuterPlate().getPlateModel();
        for (int i = 0; i < spec.numModes; ++i) omega_.push_back(pm.getNaturalFrequency_rad_s(i));
        if (spec.hasPointLoad)
            loadPoint_ =
                wing.getOuterPlate().makePoint(spec.pointLoadPoint_m[0], spec.pointLoadPoint_m[1]);
    }
    Implementation* cloneVirtual() const override { return new Implementation(*this); }
    int getNumTimeDerivativesVirtual() const override { return 0; }
    Stage getDependsOnStageVirtual(int) const override { return Stage::Acceleration; }
    void calcCachedValueVirtual(const State& s, int, Vec3& value) const override {
        value = calcRunPowers(spec_, wing_, omega_, spec_.hasPointLoad ? &loadPoint_ : nullptr, s);
    }

private:
    const ScenarioSpec& spec_;
    const FoldingWing& wing_;
    std::vector<double> omega_;
    FlexiblePlate::Point loadPoint_;
};

RunPowerMeasure::RunPowerMeasure(Subsystem& subsystem, const ScenarioSpec& spec,
                                 const FoldingWing& wing)
    : Measure_<Vec3>(subsystem, new Implementation(spec, wing), AbstractMeasure::SetHandle()) {}

}  // namespace internal
}  // namespace flexfold
