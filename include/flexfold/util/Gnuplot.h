#pragma once
/** @file
 * Plots with gnuplot (Debian: gnuplot-nox): find a PNG terminal, run a
 * script, write the PNG atomically (gnuplot draws into a temporary name that
 * is renamed when gnuplot succeeds). The script is kept next to the PNG
 * (NAME.gp, with the final PNG name) so that a user can re-plot by hand.
 * The one gnuplot helper of the project (every study's and reference
 * comparison's plots).
 */
#include <string>

namespace flexfold {

/** The outcome of an attempt to draw a plot with gnuplot. */
struct PlotOutcome {
    bool written = false;  ///< the PNG exists
    std::string message;   ///< what was done, or why not (gnuplot missing, ...)
};

/** The files a caller wrote for a result, as its JSON report names them:
 * the CSV, and the plot's PNG with the outcome of drawing it. */
struct CsvPlotFiles {
    std::string csvPath;
    std::string pngPath;  ///< reported only when plot.written
    PlotOutcome plot;
};

/** gnuplot's single-quoted string literal of s. */
std::string gnuplotQuote(const std::string& s);

/** The PNG terminal gnuplot offers ("pngcairo", else "png"), or "" when
 * gnuplot is missing or has neither (message then says which). Asks gnuplot
 * once per process. */
std::string findGnuplotPngTerminal(std::string& message);

/** Runs `scriptBody` (everything after `set terminal` / `set output`) so that
 * it draws into pngPath, width x height pixels. Never throws for a missing or
 * failing gnuplot (the outcome says why); throws std::runtime_error if the
 * script cannot be written. */
PlotOutcome plotWithGnuplot(const std::string& scriptBody, const std::string& pngPath,
                            int width_px = 1000, int height_px = 700);

}  // namespace flexfold
