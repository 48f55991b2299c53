#pragma once
/** @file
 * The folding-wing studies of the reference paper, driven by study files
 * (TOML): `torque-sweep` (Figs. 2-5), `frequencies` (Table 1, Fig. 6),
 * `excitation` (Figs. 7-9) and `compare` (one scenario in several
 * fidelities). A study is a base scenario file (examples/scenarios/) with
 * overrides and a list of cases (drive frequency × amplitude × fidelity,
 * fold angle × fidelity, ...). Each case builds its own Simbody System
 * (ScenarioRun), so cases run in parallel on a thread pool; a study can be
 * split into shards (`--shard i/n`: the cases k with k mod n = i − 1) whose
 * output folders a merge step combines into the result set an unsharded
 * run writes. Format and outputs: docs/studies.md.
 *
 * Output folder (every file written atomically, writeFileAtomically):
 *   cases/<id>/timeseries.csv   per case (time-domain studies): t_s,
 *                               theta1_deg, theta2_deg, theta1_dot_deg_s,
 *                               theta2_dot_deg_s, w_tip_m, w_tip_dot_m_s,
 *                               tip_x_m, tip_y_m, tip_z_m, eta1
 *   cases/<id>/case.json        per case: its parameters and measured
 *                               values; written last, "complete" true only
 *                               for a case that ran to its end (or stopped
 *                               on the study's divergence limit);
 *   results.csv, *.png, summary.json   the whole study (not for a shard).
 * An interrupted study writes the cases it finished, marks the stopped ones
 * (`# partial: ...` first CSV line, "complete": false) and writes a
 * summary.json with "complete": false and no results.csv.
 *
 * Errors in a study file are std::invalid_argument naming the file, line,
 * key, value and what is allowed (internal/TomlRead.h). Units: SI; angles in
 * degrees in files, radians in the structs.
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/util/RunControl.h"
#include "flexfold/wing/Scenario.h"

#include <memory>
#include <string>
#include <vector>

namespace flexfold {

namespace internal {
class Study;
}

enum class StudyKind { TorqueSweep, Frequencies, Excitation, Compare };

/** "torque-sweep", "frequencies", "excitation", "compare". */
const char* toString(StudyKind kind);
/** Throws std::invalid_argument naming the value and the allowed names. */
StudyKind studyKindFromString(const std::string& name);

/** A study: what every kind has (the base scenario with the study's
 * overrides, the fidelities, the fingerprint), and the kind's own part,
 * which holds the values of its table, makes the cases, runs a case and
 * writes the study's outputs (one type per kind, made by the reader from
 * the file's `study`). */
struct StudySpec {
    std::string fileName;  ///< the study file (for messages)
    std::string description;
    /** The base scenario with the study's overrides (model, duration, modes,
     * report interval, damping) applied. */
    ScenarioSpec base;
    std::vector<Fidelity> fidelities;
    /** FNV-1a 64 of the study, scenario and model file texts (hex): shards
     * are merged only if they were made from the same inputs. */
    std::string fingerprint;
    /** The kind's part (src/studies/internal/Study.h); null in a StudySpec not
     * read from a study file. */
    std::shared_ptr<const internal::Study> kindPart;

    /** Throws std::logic_error when kindPart is null. */
    StudyKind getKind() const;
};

/** Reads a study file; the scenario and model paths are relative to its
 * folder (or absolute). */
StudySpec loadStudyFile(const std::string& path);
StudySpec parseStudyText(const std::string& text, const std::string& fileName,
                         const std::string& baseDir);

/** One case of a study. */
struct StudyCase {
    int index = 0;   ///< 0-based, in the study's order
    std::string id;  ///< folder name under cases/, e.g. "nonlinear_f0.8Hz_A0.04Nm"
    Fidelity fidelity = Fidelity::Nonlinear;
    double frequency_Hz = 0, amplitude_N_m = 0;  ///< torque-sweep
    double foldAngle_rad = 0;                    ///< frequencies, excitation
    /** The case's scenario (the base with the case's changes). */
    ScenarioSpec scenario;
};

/** The cases, in order (fidelity fastest, then amplitude / fold angle, then frequency). */
std::vector<StudyCase> makeStudyCases(const StudySpec& spec);

/** `--shard i/n`: 1 ≤ i ≤ n ≤ 100000. */
struct StudyShard {
    int index = 1, count = 1;
    /** Parses "i/n"; throws std::invalid_argument naming the value. */
    static StudyShard parse(const std::string& text);
    bool contains(int caseIndex) const { return caseIndex % count == index - 1; }
};

struct StudyOptions {
    std::string outDir;  ///< required
    int threads = 0;     ///< 0: all local cores (std::thread::hardware_concurrency)
    StudyShard shard;
    /** A stop request ends the running cases at their next report (marked
     * partial) and starts no other. Progress: one report per line of the
     * run's log (the run's start and end, each case's start, 25 % marks and
     * result) with the line in `detail`, task the study's kind and done /
     * total the cases of this run finished; reports come from the worker
     * threads, one at a time. */
    RunControl control;
};

struct StudyRunResult {
    bool complete = false;  ///< every case of this shard finished
    bool interrupted = false;
    int casesRun = 0, casesTotal = 0;
    std::vector<std::string> caseIds;  ///< the cases this run ran (complete or not)
    std::string summaryPath;           ///< OUT/summary.json
    std::vector<std::string> plots;    ///< PNGs written (unsharded runs)
    std::vector<std::string> notes;    ///< plot messages and the like
};

/** Runs the study's cases of options.shard and, for an unsharded run
 * (shard 1/1), writes the study outputs (results.csv, plots, summary.json).
 * Throws std::invalid_argument for bad options. A failing case (integrator)
 * is a result (case.json "status"), not an exception. */
StudyRunResult runStudy(const StudySpec& spec, const StudyOptions& options);

/** Merges shard output folders of the same study (same fingerprint, every
 * case present exactly once and complete) into outDir, then writes the
 * study outputs as an unsharded run does. Throws std::invalid_argument
 * naming the folder and the problem (missing or incomplete case, different
 * study). */
StudyRunResult mergeStudyShards(const StudySpec& spec, const std::vector<std::string>& shardDirs,
                                const std::string& outDir,
                                const RunControl& control = RunControl());

/** Dominant frequency [Hz] of uniformly sampled x (mean removed, Hann
 * window, zero-padded FFT, parabolic peak refinement); 0 for fewer than 8
 * samples or a constant signal. dt > 0 [s]. */
double calcDominantFrequency(const std::vector<double>& x, double dt_s);

/** λ = ω a² √(ρh/D) of the outer plate (a its span, D = E h³/(12(1 − ν²))),
 * for ω [rad/s]: the paper's non-dimensional frequency. */
double calcPlateLambda(const PlateModelSpec& plate, double omega_rad_s);

}  // namespace flexfold
