#pragma once
// The scenario runner's sampling, in three pieces that each do one thing:
// RunHealth (is the state still sound?), EnergyLedger (the energy balance
// E - E0 - W_act - W_load + D and its work integrals) and TimeSeriesRecorder
// (the CSV rows), driven by RunSampler, which a PeriodicEventReporter calls
// at every sample time. Progress goes through the run's RunControl.
#include "flexfold/element/PlateValidity.h"
#include "flexfold/util/RunControl.h"
#include "flexfold/wing/FoldingWing.h"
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

/** ∫ f dt over samples by Simpson's rule over pairs of intervals (exact for
 * cubics; the unequal-interval form), with the trapezoid over a trailing
 * unpaired interval when the value is read between pairs. */
class SimpsonIntegral {
public:
    void start(double t, double f);
    void add(double t, double f);
    double value() const { return value_; }

private:
    double t0_ = 0, f0_ = 0, t1_ = 0, f1_ = 0;  // the pair's start, and its middle (if pending)
    bool pending_ = false;
    double done_ = 0;   // integral up to t0
    double value_ = 0;  // integral up to the latest sample
};

/** The energy balance of a run: the energy E of the system against the
 * work of the actuators and loads and the modal damping loss. */
class EnergyLedger {
public:
    /** One sample: powers [W], the damping dissipation rate D [W], kinetic,
     * strain and total energy [J]. The first sample starts the integrals. */
    void add(double t, double actuatorPower, double loadPower, double dampingRate,
             double kineticEnergy, double strainEnergy, double energy);
    double initialEnergy() const { return E0_; }
    double energy() const { return E_; }
    double actuatorWork() const { return actuator_.value(); }
    double loadWork() const { return load_.value(); }
    double dampingLoss() const { return damping_.value(); }
    /** E - E0 - W_act - W_load + D: energy created by the integration. */
    double residual() const;
    /** max(|W_act| + |W_load|, D, max KE + max strain): what moved. */
    double scale() const;

private:
    SimpsonIntegral actuator_, load_, damping_;
    bool started_ = false;
    double lastT_ = 0;
    double E0_ = 0, E_ = 0, maxKE_ = 0, maxStrain_ = 0;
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
    /** Checked on completed Simpson pairs only (sampleCount even) and not in
     * the first 16 samples, where the work integrals are not yet accurate. */
    void checkEnergyBalance(const EnergyLedger& ledger, long sampleCount, double t) const;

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
    RunSampler(const ScenarioSpec& spec, const SimTK::MultibodySystem& system,
               const FoldingWing& wing, int rowEvery, double maxConstraintError_m);
    /** Starts a new run (clears everything sampled before). */
    void begin(const RunControl& control);
    /** One sample of `s` (a row if it falls on one, or forceRow). */
    void sample(const SimTK::State& s, bool forceRow);
    /** Throws RunStopped if a stop was requested. */
    void checkStop(double t) const;

    const EnergyLedger& getLedger() const { return ledger_; }
    const TimeSeriesRecorder& getRecorder() const { return recorder_; }
    double getLastTime() const { return lastT_; }
    double getMaxAbsTipDeflection() const { return maxW_; }
    double getTimeOfMaxTipDeflection() const { return tMaxW_; }
    double getLastTipDeflection() const { return lastW_; }
    const std::vector<double>& getLastAngles_deg() const { return lastAngles_; }
    /** The worst validity of the outer plate over the samples, and when. */
    const PlateValidity& getWorstValidity() const { return worstValidity_; }
    double getTimeOfWorstValidity() const { return tWorstValidity_; }

private:
    const ScenarioSpec& spec_;
    const SimTK::MultibodySystem& system_;
    const FoldingWing& wing_;
    int rowEvery_;
    RunHealth health_;
    std::vector<double> omega_;  // Ritz ω of the retained modes
    RunControl control_;
    EnergyLedger ledger_;
    TimeSeriesRecorder recorder_;
    long samples_ = 0;
    double lastT_ = -1;
    double maxW_ = 0, tMaxW_ = 0, lastW_ = 0;
    std::vector<double> lastAngles_;
    int nextProgress_ = 1;
    PlateValidityMonitor validity_;
    PlateValidity worstValidity_;
    double tWorstValidity_ = 0;
};

}  // namespace internal
}  // namespace flexfold
