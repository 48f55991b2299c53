#include "cli/Interrupt.h"

#include <signal.h>

namespace flexfold {
namespace cli {

namespace {

volatile std::sig_atomic_t gSignal = 0;
bool gGuardActive = false;
struct sigaction gOldInt, gOldTerm;

extern "C" void onInterruptSignal(int sig) {
    if (gSignal != 0) {
        // Second signal: the default action, now.
        ::signal(sig, SIG_DFL);
        ::raise(sig);
        return;
    }
    gSignal = sig;
}

}  // namespace

Interrupted::Interrupted(int signalNumber, const std::string& message)
    : std::runtime_error(message), signal_(signalNumber) {}

std::string signalName(int s) {
    if (s == SIGINT) return "SIGINT";
    if (s == SIGTERM) return "SIGTERM";
    return "signal " + std::to_string(s);
}

InterruptGuard::InterruptGuard() {
    if (gGuardActive) throw std::logic_error("InterruptGuard: guards do not nest");
    gGuardActive = true;
    gSignal = 0;
    struct sigaction sa {};
    sa.sa_handler = onInterruptSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a blocking read returns EINTR
    ::sigaction(SIGINT, &sa, &gOldInt);
    ::sigaction(SIGTERM, &sa, &gOldTerm);
}

InterruptGuard::~InterruptGuard() {
    ::sigaction(SIGINT, &gOldInt, nullptr);
    ::sigaction(SIGTERM, &gOldTerm, nullptr);
    gGuardActive = false;
}

const volatile std::sig_atomic_t* InterruptGuard::getFlag() const {
    return &gSignal;
}

int InterruptGuard::getSignal() const {
    return gSignal;
}

void InterruptGuard::throwIfInterrupted(const std::string& what, const std::string& detail) const {
    const int s = gSignal;
    if (s == 0) return;
    throw Interrupted(
        s, what + ": interrupted by " + signalName(s) + (detail.empty() ? "" : "; " + detail));
}

}  // namespace cli
}  // namespace flexfold
