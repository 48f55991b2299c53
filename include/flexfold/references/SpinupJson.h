#pragma once
/** @file
 * The JSON report of a Kane-Ryan-Banerjee spin-up run (`flexfold spinup
 * --json`; the run itself: KaneSpinup.h).
 */
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/util/Gnuplot.h"

#include <string>

namespace flexfold {

/** The JSON text (two-space indent) of a spin-up run: the options that
 * define it (omega_s_rad_s, spinup_time_s, fidelity, modes, duration_s,
 * integrator, accuracy, and spectral_radius for generalized-alpha), the
 * result (first_frequency_rad_s, min_tip_deflection_m, time_of_min_s,
 * max_tip_deflection_m, time_of_max_s, tip_deflection_at_spinup_end_m when
 * the run reached Ts, diverged, stop_reason, end_time_s, steps, samples) and
 * the files: csv, plot (the PNG, or null when none was drawn),
 * plot_message. Keys in alphabetical order, non-finite numbers as null. */
std::string spinupResultJson(const SpinupResult& result, const SpinupOptions& options,
                             const CsvPlotFiles& files);

}  // namespace flexfold
