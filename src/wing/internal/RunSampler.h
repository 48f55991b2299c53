#pragma once
// The scenario runner's sampling, in three pieces that each do one thing:
// RunHealth (is the state still sound?), EnergyLedger (the energy balance
// E - E0 - W_act - W_load + D, with the work integrals of RunPowers.h) and TimeSeriesRecorder
// (the CSV rows), driven by RunSampler, which a PeriodicEventReporter calls
// at every report time. Progress goes through the run's RunControl.
#include "flexfold/element/PlatePointSupport.h"
#include "flexfold/element/PlateValidity.h"
#include "flexfold/element/PlateWatch.h"
#include "flexfold/util/RunControl.h"
#include "flexfold/wing/FoldingWing.h"
#include "flexfold/wing/ScenarioResult.h"
#include "flexfold/wing/ScenarioSpec.h"

#include "SimTKsimbody.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** Why a run stops early, thrown from the sampler. */
struct RunStopped : std::runtime_error {
    double t;
    RunStopped(const std::string& why, double time) : std::runtime_error(why), t(time) {}
};

/** The energy balance of a run: the energy E of the system against the
 * work of the actuators and loads and the modal damping loss. */
class EnergyLedger {
public:
    /** One sample: the work integrals (actuator work, load work [J] and the
     * damping loss [J], integrated with the motion: RunPowers.h), kinetic,
     * strain and total energy [J]. The first sample sets E0. */
    void add(double actuatorWork, double loadWork, double dampingLoss, double kineticEnergy,
             double strainEnergy, double energy);
    double initialEnergy() const { return E0_; }
    double energy() const { return E_; }
    double actuatorWork() const { return actuator_; }
    double loadWork() const { return load_; }
    double dampingLoss() const { return damping_; }
    /** E - E0 - W_act - W_load + D: energy created by the integration. */
    double residual() const;
    /** The largest |residual()| over the samples. */
    double maxAbsResidual() const { return maxAbsResidual_; }
    /** max(max over the run of |W_act| + |W_load|, D, max KE + max
     * strain): the energy that moved (work that lifts the wing against
     * gravity and lowers it again counts, though it nets to zero). */
    double scale() const;

private:
    bool started_ = false;
    double actuator_ = 0, load_ = 0, damping_ = 0, maxWork_ = 0;
    double E0_ = 0, E_ = 0, maxKE_ = 0, maxStrain_ = 0, maxAbsResidual_ = 0;
};

/** The health checks of a run; each throws RunStopped with the reason. */
class RunHealth {
public:
    RunHealth(double maxConstraintError_m, double constraintErrorFactor, double maxEnergyGrowth)
        : maxConstraintError_(maxConstraintError_m),
          factor_(constraintErrorFactor),
          maxEnergyGrowth_(maxEnergyGrowth) {}
    void checkState(const SimTK::State& s) const;
    void checkConstraintError(double error_m, double t) const;
    void checkFinite(double tipDeflection_m, double energy_J, double t) const;
    /** Not checked in the first kEnergyCheckGraceReports reports. */
    void checkEnergyBalance(const EnergyLedger& ledger, long reportCount, double t) const;
    static constexpr long kEnergyCheckGraceReports = 16;

private:
    double maxConstraintError_, factor_, maxEnergyGrowth_;
};

/** The rows of OUT/timeseries.csv. */
class TimeSeriesRecorder {
public:
    void setColumns(std::vector<std::string> columns) { columns_ = std::move(columns); }
    const std::vector<std::string>& getColumns() const { return columns_; }
    /** Appends a row (one value per column); throws RunStopped naming the
     * column of a non-finite value. */
    void addRow(const std::vector<double>& row, double t);
    int getNumRows() const { return rows_; }
    /** The whole file: the optional partial line, the comment header, the
     * column names and the rows. */
    std::string csvText(const std::string& partialLine, const std::string& header) const;
    void clear();

private:
    std::vector<std::string> columns_;
    std::string rowsText_;
    int rows_ = 0;
};

/** Samples a scenario run: health, energy, rows and progress. */
class RunSampler {
public:
    /** `work` integrates (P_act, P_load, D) of RunPowers.h; every sample is
     * a CSV row. `supports` (the run's, kept alive by the caller) are
     * recorded at every sample: their errors and reactions (the latter
     * need Acceleration, so a run with supports realizes its samples
     * there). */
    RunSampler(const ScenarioSpec& spec, const SimTK::MultibodySystem& system,
               const FoldingWing& wing, const SimTK::Measure_<SimTK::Vec3>& work,
               double maxConstraintError_m, const std::vector<PlatePointSupport>& supports);
    /** Starts a new run (clears everything sampled before). */
    void begin(const RunControl& control);
    /** One sample (and CSV row) of `s`. */
    void sample(const SimTK::State& s);
    /** Throws RunStopped if a stop was requested. */
    void checkStop(double t) const;

    const EnergyLedger& getLedger() const { return ledger_; }
    const TimeSeriesRecorder& getRecorder() const { return recorder_; }
    double getLastTime() const { return lastT_; }
    double getMaxAbsTipDeflection() const { return maxW_; }
    double getTimeOfMaxTipDeflection() const { return tMaxW_; }
    double getLastTipDeflection() const { return lastW_; }
    const std::vector<double>& getLastAngles_deg() const { return lastAngles_; }
    /** The worst validity of the outer plate over the samples, and when
     * (PlateWatch's tracker: the same checks as a PlateWatch). */
    const PlateValidity& getWorstValidity() const { return validity_.getWorst(); }
    double getTimeOfWorstValidity() const { return validity_.getTimeOfWorst(); }
    /** One record per support, in the order given. */
    const std::vector<ScenarioSupportRecord>& getSupportRecords() const { return supportRecords_; }

private:
    const ScenarioSpec& spec_;
    const SimTK::MultibodySystem& system_;
    const FoldingWing& wing_;
    SimTK::Measure_<SimTK::Vec3> work_;
    SimTK::Stage stage_ = SimTK::Stage::Dynamics;  // to realize a sample to
    RunHealth health_;
    RunControl control_;
    EnergyLedger ledger_;
    TimeSeriesRecorder recorder_;
    long samples_ = 0;
    double lastT_ = -1;
    double maxW_ = 0, tMaxW_ = 0, lastW_ = 0;
    std::vector<double> lastAngles_;
    int nextProgress_ = 1;
    PlateValidityTracker validity_;
    const std::vector<PlatePointSupport>& supports_;
    std::vector<ScenarioSupportRecord> supportRecords_;
};

}  // namespace internal
}  // namespace flexfold
