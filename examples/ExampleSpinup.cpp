// ExampleSpinup: the Kane-Ryan-Banerjee spin-up, linear against nonlinear.
//
// A 10 m beam-like plate (EI = 1.4e4 N m², 1.2 kg/m, Poisson's ratio 0) is
// spun up about its hinge line (the bending is in the plane of rotation) by
// the smooth schedule θ(t) of Kane, Ryan & Banerjee (1987): the rate rises
// from 0 to Ωs in Ts = 15 s and is then held. The beam's first natural
// frequency is ω1 ≈ 3.8 rad/s. The linear (no foreshortening) model loses
// its bending stiffness once the spin rate passes ω1 and diverges; the
// nonlinear model, whose foreshortening couples the bending to the
// centrifugal load, stays bounded and settles back near zero deflection.
//
// Usage: ExampleSpinup [OMEGA_S_rad_s=6] [MODES=4]. Headless; prints the tip
// deflection (rotating frame, normal to the undeformed plate) every second.
#include "flexfold/references/KaneSpinup.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
    try {
        const double omegaS = argc > 1 ? std::atof(argv[1]) : 6.0;
        const int modes = argc > 2 ? std::atoi(argv[2]) : 4;

        flexfold::SpinupOptions options;
        options.profile.finalRate_rad_s = omegaS;
        options.numModes = modes;
        options.reportInterval_s = 0.01;

        std::printf(
            "Kane-Ryan-Banerjee spin-up: L = %g m, EI = %g N m^2, m = %g kg/m, Omega_s = %g rad/s, "
            "T_s = %g s, %d modes\n",
            options.beam.length_m, options.beam.bendingStiffness_N_m2,
            options.beam.massPerLength_kg_m, omegaS, options.profile.spinupTime_s, modes);
        std::printf(
            "The plate stands in for the beam: chord %g m, thickness %g m, so E = %.4g Pa, rho = "
            "%g kg/m^3.\n\n",
            options.beam.chord_m, options.beam.thickness_m,
            12 * options.beam.bendingStiffness_N_m2 /
                (options.beam.chord_m * std::pow(options.beam.thickness_m, 3)),
            options.beam.massPerLength_kg_m / (options.beam.chord_m * options.beam.thickness_m));

        options.fidelity = flexfold::Fidelity::Linear;
        const flexfold::SpinupResult lin = flexfold::runSpinup(options);
        options.fidelity = flexfold::Fidelity::Nonlinear;
        const flexfold::SpinupResult nl = flexfold::runSpinup(options);

        std::printf("first bending frequency omega1 = %.4g rad/s\n\n", nl.firstFrequency_rad_s);
        std::printf("%6s %12s %16s %16s\n", "t [s]", "rate [rad/s]", "linear tip [m]",
                    "nonlinear tip [m]");
        auto at = [](const flexfold::SpinupResult& r, double t, double& w) {
            for (const auto& s : r.history)
                if (std::abs(s.t_s - t) < 1e-6) {
                    w = s.tipDeflection_m;
                    return true;
                }
            return false;
        };
        for (int k = 0; k <= int(options.duration_s); ++k) {
            const double t = k;
            double wl = 0, wn = 0;
            char lcell[32] = "(diverged)", ncell[32] = "(diverged)";
            if (at(lin, t, wl)) std::snprintf(lcell, sizeof lcell, "%.5f", wl);
            if (at(nl, t, wn)) std::snprintf(ncell, sizeof ncell, "%.5f", wn);
            std::printf("%6.1f %12.4f %16s %16s\n", t, options.profile.rate(t), lcell, ncell);
        }
        std::printf("\nlinear:    %s\n",
                    lin.diverged ? ("diverged: " + lin.stopReason).c_str() : "completed");
        std::printf(
            "nonlinear: %s; min tip %.4f m at t = %.2f s, max %.4f m at t = %.2f s (%d steps)\n",
            nl.diverged ? ("diverged: " + nl.stopReason).c_str() : "completed",
            nl.minTipDeflection_m, nl.timeOfMin_s, nl.maxTipDeflection_m, nl.timeOfMax_s,
            nl.numSteps);
        std::printf(
            "\nThe linear model has no geometric stiffening: its rotating-frame stiffness is\n"
            "omega1^2 - Omega^2, negative once Omega > omega1 = %.3g rad/s, so it diverges.\n"
            "The nonlinear model gains +1.193 Omega^2 from the centrifugal tension (net +0.193 "
            "Omega^2)\n"
            "and lags by at most %.0f cm before returning to the steady spin.\n",
            nl.firstFrequency_rad_s, -100 * nl.minTipDeflection_m);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ExampleSpinup: error: %s\n", e.what());
        return 1;
    }
}
