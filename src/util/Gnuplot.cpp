#include "flexfold/util/Gnuplot.h"

#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/ChildProcess.h"

#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include <unistd.h>

namespace flexfold {

namespace {

// gnuplot with the given arguments, stdin from /dev/null, its standard output
// and error captured.
ChildProcessResult runGnuplot(const std::string& gnuplot, const std::vector<std::string>& args) {
    ChildProcessOptions o;
    o.program = gnuplot;
    o.arguments = args;
    o.captureOutput = true;
    return runChildProcess(o);
}

}  // namespace

std::string gnuplotQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'')
            q += "''";
        else
            q += c;
    }
    return q + "'";
}

std::string findGnuplotPngTerminal(std::string& message) {
    static std::once_flag once;
    static std::string terminal, why;
    std::call_once(once, [] {
        const std::string gnuplot = findProgram("gnuplot");
        const std::string out =
            gnuplot.empty() ? std::string() : runGnuplot(gnuplot, {"-e", "set terminal"}).output;
        if (gnuplot.empty()) {
            why = "gnuplot is not on PATH: no plot written (install gnuplot-nox)";
        } else if (out.find("pngcairo") != std::string::npos) {
            terminal = "pngcairo";
        } else if (out.find(" png ") != std::string::npos) {
            terminal = "png";
        } else {
            why = "gnuplot has neither the pngcairo nor the png terminal: no plot written";
        }
    });
    message = why;
    return terminal;
}

PlotOutcome plotWithGnuplot(const std::string& scriptBody, const std::string& pngPath, int width_px,
                            int height_px) {
    PlotOutcome r;
    const std::string terminal = findGnuplotPngTerminal(r.message);
    if (terminal.empty()) return r;
    // Temporary names carry the thread as well as the process: study cases
    // plot from several threads at once.
    static std::mutex counterMutex;
    static unsigned long counter = 0;
    unsigned long serial;
    {
        std::lock_guard<std::mutex> lock(counterMutex);
        serial = ++counter;
    }
    const std::string tag = std::to_string(::getpid()) + "." + std::to_string(serial);
    const std::string tmpPng = pngPath + ".tmp." + tag;
    const std::string size = std::to_string(width_px) + "," + std::to_string(height_px);
    const std::string head = "set terminal " + terminal + " size " + size + "\nset output ";
    const std::string script = head + gnuplotQuote(tmpPng) + "\n" + scriptBody + "\nset output\n";
    const std::string kept = head + gnuplotQuote(pngPath) + "\n" + scriptBody + "\nset output\n";
    const std::string scriptPath = pngPath.substr(0, pngPath.rfind('.')) + ".gp";
    writeFileAtomically(scriptPath, kept);
    const std::string runPath = scriptPath + ".run." + tag;
    writeFileAtomically(runPath, script);
    const ChildProcessResult run = runGnuplot("gnuplot", {runPath});
    std::remove(runPath.c_str());
    if (!run.succeeded()) {
        std::remove(tmpPng.c_str());
        r.message =
            "gnuplot failed: " + run.message + (run.output.empty() ? "" : "\n" + run.output);
        return r;
    }
    if (std::rename(tmpPng.c_str(), pngPath.c_str()) != 0) {
        std::remove(tmpPng.c_str());
        r.message = "gnuplot wrote no image for '" + pngPath + "'";
        return r;
    }
    r.written = true;
    r.message =
        "plot written to " + pngPath + " (gnuplot, " + terminal + "; script " + scriptPath + ")";
    return r;
}

}  // namespace flexfold
