// The fold-angle cases shared by the frequencies and the excitation studies
// (studies/internal/StudyParts.h).
#include "studies/internal/StudyParts.h"

#include "util/Require.h"

namespace flexfold {
namespace internal {

namespace {

StudyHinge readStudyHinge(TableReader& r, const std::string& prefix) {
    StudyHinge h;
    const std::string mode = r.getString(prefix + "_hinge", "servo", {"servo", "locked"});
    h.mode = mode == "locked" ? StudyHinge::Mode::Locked : StudyHinge::Mode::Servo;
    if (h.mode == StudyHinge::Mode::Servo) {
        h.stiffness_N_m_rad =
            r.getDouble(prefix + "_stiffness_N_m_rad", Range::positive(), "N m/rad");
        h.damping_N_m_s_rad =
            r.getDouble(prefix + "_damping_N_m_s_rad", 0.0, Range::nonNegative(), "N m s/rad");
    } else {
        for (const std::string& k : {prefix + "_stiffness_N_m_rad", prefix + "_damping_N_m_s_rad"})
            if (r.has(k)) r.fail(k, "only for " + prefix + "_hinge = \"servo\"");
    }
    return h;
}

HingeActuation studyHingeActuation(const StudyHinge& h, double angle_rad) {
    if (h.mode == StudyHinge::Mode::Locked) return HingeActuation::locked(angle_rad);
    return HingeActuation::servo(AngleSchedule::constant(angle_rad), h.stiffness_N_m_rad,
                                 h.damping_N_m_s_rad);
}

}  // namespace

std::vector<std::string> FoldAngleCases::getKeys() {
    return {"fold_angles_deg",        "root_hinge", "root_stiffness_N_m_rad",
            "root_damping_N_m_s_rad", "fold_hinge", "fold_stiffness_N_m_rad",
            "fold_damping_N_m_s_rad"};
}

void FoldAngleCases::read(const toml::table& root, TableReader& r) {
    const std::vector<double> a =
        readNumberArray(root, r, "fold_angles_deg", Range::closed(-180, 180), "deg", 1, 1000);
    for (double x : a) foldAngles_rad.push_back(x * kDeg);
    rootHinge = readStudyHinge(r, "root");
    foldHinge = readStudyHinge(r, "fold");
}

std::vector<StudyCase> FoldAngleCases::makeCases(const StudySpec& spec) const {
    std::vector<StudyCase> cases;
    for (double a : foldAngles_rad)
        for (Fidelity fid : spec.fidelities) {
            StudyCase c;
            c.fidelity = fid;
            c.foldAngle_rad = a;
            c.id = std::string(toString(fid)) + "_fold" + formatCaseIdNumber(a / kDeg) + "deg";
            c.scenario = spec.base;
            c.scenario.hinges[0].actuation = studyHingeActuation(rootHinge, 0.0);
            c.scenario.hinges[0].torque = TimeSignal();
            c.scenario.hinges[1].actuation = studyHingeActuation(foldHinge, a);
            c.scenario.hinges[1].torque = TimeSignal();
            cases.push_back(std::move(c));
        }
    return cases;
}

std::string FoldAngleCases::describeSameId(const std::string& table, const StudyCase& first,
                                           const StudyCase& second) {
    return "[" + table + "] fold_angles_deg " + formatNumber(first.foldAngle_rad / kDeg) + " and " +
           formatNumber(second.foldAngle_rad / kDeg);
}

}  // namespace internal
}  // namespace flexfold
