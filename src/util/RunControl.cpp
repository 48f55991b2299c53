#include "flexfold/util/RunControl.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>

namespace flexfold {

double ProgressReport::fraction() const {
    if (!(total > 0)) return 0;
    return std::clamp(done / total, 0.0, 1.0);
}

std::string RunControl::stopReason() const {
    if (!stopRequested()) return "";
    const int sig = *stopFlag;
    if (sig == SIGINT) return "interrupted by SIGINT";
    if (sig == SIGTERM) return "interrupted by SIGTERM";
    return "interrupted by a signal";
}

void RunControl::progress(const ProgressReport& report) const {
    if (onProgress) onProgress(report);
}

void RunControl::progress(const std::string& task, double done, double total,
                          const std::string& detail) const {
    if (!onProgress) return;
    ProgressReport r;
    r.task = task;
    r.done = done;
    r.total = total;
    r.detail = detail;
    onProgress(r);
}

std::function<void(const ProgressReport&)> makeProgressPrinter(std::ostream& out, bool terminal) {
    const auto start =
        std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    return [&out, terminal, start](const ProgressReport& r) {
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count();
        const double f = r.fraction();
        char pct[16];
        std::snprintf(pct, sizeof pct, "%3d%%", int(100 * f + 1e-9));
        char w[32];
        std::snprintf(w, sizeof w, "(wall %.1f s)", wall);
        const bool last = f >= 1.0;
        if (terminal) out << '\r';
        out << "flexfold " << r.task << ": " << pct << "  " << r.detail << "  " << w;
        if (terminal) out << "\033[K";  // clear what a longer earlier line left
        if (!terminal || last) out << '\n';
        out << std::flush;
    };
}

}  // namespace flexfold
