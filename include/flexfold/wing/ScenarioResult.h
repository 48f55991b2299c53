#pragma once
/** @file
 * What a scenario run returns and writes as OUT/summary.json, with the
 * render outputs a caller that drew the run's frames adds to it. toJson is
 * the one writer of summary.json; nothing throws but writeSummary (a file
 * that cannot be written).
 */
#include "flexfold/element/PlateValidity.h"
#include "flexfold/wing/ScenarioSpec.h"

#include <optional>
#include <string>
#include <vector>

namespace flexfold {

/** What a rendered run wrote besides the CSV and the summary (flexfold run
 * with frames). Each key is in summary.json only when its value is set. */
struct ScenarioRenderOutputs {
    std::optional<int> frames;                ///< "frames": the number of frames drawn
    std::optional<std::string> framesFolder;  ///< "frames_folder": where they are
    std::optional<std::string> videoMp4;      ///< "video_mp4": the MP4 made of them
    std::optional<std::string> videoGif;      ///< "video_gif": the GIF made of them
    std::optional<std::string> contactSheet;  ///< "contact_sheet": the contact sheet (PNG)
};

/** What a run measured of one of its supports ([[supports]], in file order;
 * ScenarioRun::getSupports()), over the samples. */
struct ScenarioSupportRecord {
    double maxPositionError_m = 0;  ///< largest PlatePointSupport::calcPositionError
    double maxReaction_N = 0;       ///< largest |force on the plate| (findForceOnPlateInGround)
    double timeOfMaxReaction_s = 0;
    SimTK::Vec3 finalReaction_N{0};  ///< force on the plate at the last sample, in Ground
};

struct ScenarioResult {
    bool complete = false;
    std::string failure;   ///< why it stopped early ("" if complete)
    double endTime_s = 0;  ///< last recorded time
    double wallTime_s = 0;
    int steps = 0;  ///< integrator steps taken
    /** realize(Acceleration) calls of the integration (SystemStepper), not
     * counting the sampler's one per report. */
    long realizations = 0;
    /** What integrated which stretch (one entry for a fixed method; the
     * probes and chosen stretches of "auto"), and its one-line account. */
    std::vector<SystemStepper::MethodSegment> methodHistory;
    int methodSwitches = 0;
    std::string methodSummary;
    int rows = 0;  ///< CSV rows
    double maxAbsTipDeflection_m = 0, timeOfMaxTipDeflection_s = 0;
    double finalTipDeflection_m = 0;
    std::vector<double> finalAngles_deg;
    double initialEnergy_J = 0, finalEnergy_J = 0;
    double actuatorWork_J = 0;  ///< ∫ Σ τ θ̇ dt (hinge torques, servo, Motion)
    double loadWork_J = 0;      ///< ∫ power of the plate loads dt
    double dampingLoss_J = 0;   ///< ∫ Σ 2ζω η̇² dt
    /** E_final − E_0 − W_act − W_load + D_damp (0 up to the integrator
     * error: the work integrals are integrated with the motion; stops'
     * losses are in here too). */
    double energyResidual_J = 0;        ///< at the end of the run
    double maxAbsEnergyResidual_J = 0;  ///< the largest |residual| over the samples
    double energyScale_J = 0;  ///< for the relative residual: max(max |W(t)|, D, max KE + strain)
    /** "" or a warning that the energy balance was off by more than 1 % of
     * energyScale_J at some sample (maxAbsEnergyResidual_J): the run
     * finished, but its integration is not accurate (flexfold run prints it;
     * summary.json's energy.warning). Converged runs close the balance to
     * 1e-6 of the scale or better. */
    std::string energyBalanceWarning() const;
    /** The outer plate's worst validity over the samples (PlateValidity.h). */
    PlateValidity plateValidity;
    double timeOfWorstValidity_s = 0;
    /** One per [[supports]] entry, in file order. summary.json lists every
     * attachment of the run ("attachments": carried masses, point loads,
     * supports with these records, springs) with its file parameters. */
    std::vector<ScenarioSupportRecord> supports;
    /** Set by the caller that rendered the run (ScenarioRun::run leaves it
     * empty). */
    ScenarioRenderOutputs render;
    /** The summary as JSON text. */
    std::string toJson(const ScenarioSpec& spec) const;
    /** Writes toJson(spec) to outDir/summary.json atomically (AtomicWrite.h);
     * throws std::runtime_error naming the file if it cannot be written. */
    void writeSummary(const std::string& outDir, const ScenarioSpec& spec) const;
};

}  // namespace flexfold
