#pragma once
// What several study kinds share: the time-domain case (torque sweep,
// excitation, compare: a ScenarioRun recorded at the report interval into
// timeseries.csv and measured over the analysis window) and the fold-angle
// cases (frequencies, excitation: the wing held at each fold angle by its
// hinges).
#include "studies/internal/Study.h"

#include "io/internal/TomlRead.h"

#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** The columns of a time-domain case's timeseries.csv. */
const std::vector<std::string>& getTimeSeriesColumns();

/** A study whose cases are time-domain runs. */
class TimeDomainStudy : public Study {
public:
    Json runCase(const StudySpec& spec, const StudyCase& c,
                 const CaseRunContext& context) const override;
    std::string describeResult(const Json& caseJson) const override;

protected:
    /** window_start_s of table r (default 0): 0 <= value < duration_s. */
    void readWindowStart(TableReader& r, const StudySpec& spec);
    /** divergence_limit_m of table r (default: the outer plate's span). */
    void readDivergenceLimit(TableReader& r, const StudySpec& spec);

    /** Analysis window [windowStart_s, duration] [s]. */
    double windowStart_s = 0;
    /** A case stops (as "diverged", a result) when |w_tip| exceeds this [m]. */
    double divergenceLimit_m = 0;
};

/** How a hinge is held in a fold-angle case. */
struct StudyHinge {
    enum class Mode { Locked, Servo };
    Mode mode = Mode::Servo;
    double stiffness_N_m_rad = 0;  ///< Servo: k > 0
    double damping_N_m_s_rad = 0;  ///< Servo: c >= 0
};

/** The wing at each fold angle, root and fold hinges held as given. */
struct FoldAngleCases {
    std::vector<double> foldAngles_rad;
    StudyHinge rootHinge, foldHinge;

    /** The keys read by read(). */
    static std::vector<std::string> getKeys();
    /** Reads fold_angles_deg and the hinges of table r. */
    void read(const toml::table& root, TableReader& r);
    /** Per fold angle, per fidelity: the base scenario with the hinges held
     * at the angle and no hinge torques. */
    std::vector<StudyCase> makeCases(const StudySpec& spec) const;
    /** "[table] fold_angles_deg A and B". */
    static std::string describeSameId(const std::string& table, const StudyCase& first,
                                      const StudyCase& second);
};

}  // namespace internal
}  // namespace flexfold
