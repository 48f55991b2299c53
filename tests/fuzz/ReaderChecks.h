#pragma once
/** @file
 * The contract of flexfold's file readers on arbitrary input, shared by the
 * libFuzzer targets (tests/fuzz/...Fuzz.cpp) and the regression-corpus test
 * (tests/FuzzCorpusTest.cpp), so that both check exactly the same thing.
 *
 * An input has exactly two acceptable outcomes:
 *  - Accepted: the returned spec keeps every documented promise (finite
 *    values in their ranges, consistency between fields) and the library's
 *    own validate() agrees;
 *  - Refused: std::invalid_argument whose message names the file at fault.
 * Anything else (another exception type, a broken invariant, a message that
 * names no file) is a Failure, described in `detail`. Crashes, hangs and
 * sanitizer reports are caught by the harness around these functions.
 *
 * Readers: parsePlateModelText (ModelFile.h), parseFoldingWingText and
 * parseScenarioText (Scenario.h). File formats: docs/file-formats.md.
 */
#include "flexfold/io/ModelFile.h"
#include "flexfold/wing/Scenario.h"

#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <typeinfo>

namespace flexfold {
namespace fuzz {

enum class Outcome { Accepted, Refused, Failure };

struct CheckResult {
    Outcome outcome = Outcome::Failure;
    std::string detail;  ///< the refusal message, or what went wrong
};

namespace detail {

inline bool finite(double v) {
    return std::isfinite(v);
}

/** Empty if the planform, material and options keep every promise of
 * docs/file-formats.md, else the first broken one. */
inline std::string brokenInvariant(const PlateModelSpec& spec) {
    const Planform& p = spec.planform;
    const Material& m = spec.material;
    const PlateModelOptions& o = spec.options;
    constexpr double halfPi = 1.57079632679489661923;
    const int maxFn = PlateModelOptions::kMaxFunctionsPerDirection;
    const int maxQ = PlateModelOptions::kMaxQuadratureOrder;
    if (!(finite(p.span_m) && p.span_m > 0)) return "span_m finite and > 0";
    if (!(finite(p.rootChord_m) && p.rootChord_m > 0)) return "root_chord_m finite and > 0";
    if (!(finite(p.leadingEdgeSweep_rad) && std::abs(p.leadingEdgeSweep_rad) < halfPi))
        return "|leading-edge sweep| < 90 deg";
    if (!(finite(p.trailingEdgeSweep_rad) && std::abs(p.trailingEdgeSweep_rad) < halfPi))
        return "|trailing-edge sweep| < 90 deg";
    if (!(finite(p.tipChord()) && p.tipChord() > 0)) return "tip chord finite and > 0";
    if (!(finite(m.youngsModulus_Pa) && m.youngsModulus_Pa > 0)) return "E finite and > 0";
    if (!(finite(m.poissonRatio) && m.poissonRatio > -1 && m.poissonRatio < 0.5))
        return "-1 < nu < 0.5";
    if (!(finite(m.density_kg_m3) && m.density_kg_m3 > 0)) return "density finite and > 0";
    if (!(finite(m.thickness_m) && m.thickness_m > 0)) return "thickness finite and > 0";
    if (!(o.spanwiseFunctions >= 1 && o.spanwiseFunctions <= maxFn))
        return "1 <= spanwise <= kMaxFunctionsPerDirection";
    if (!(o.chordwiseFunctions >= 1 && o.chordwiseFunctions <= maxFn))
        return "1 <= chordwise <= kMaxFunctionsPerDirection";
    if (!(o.quadratureOrderSpan == 0 ||
          (o.quadratureOrderSpan >= o.spanwiseFunctions + 2 && o.quadratureOrderSpan <= maxQ)))
        return "quadrature_span 0 or spanwise + 2 .. kMaxQuadratureOrder";
    if (!(o.quadratureOrderChord == 0 ||
          (o.quadratureOrderChord >= o.chordwiseFunctions + 2 && o.quadratureOrderChord <= maxQ)))
        return "quadrature_chord 0 or chordwise + 2 .. kMaxQuadratureOrder";
    try {  // the library's own validation must agree with the reader's
        p.validate();
        m.validate();
        o.validate();
    } catch (const std::invalid_argument& e) {
        return std::string("the reader accepted a model that validate() refuses: ") + e.what();
    }
    return {};
}

inline std::string brokenInvariant(const FoldingWingFileSpec& w) {
    const std::string plate = brokenInvariant(w.outerPlate);
    if (!plate.empty()) return "[outer] " + plate;
    if (w.innerPanels.empty()) return "at least one inner panel";
    for (const RigidPanel& p : w.innerPanels) {
        if (!(finite(p.thickness_m) && p.thickness_m > 0))
            return "[inner] thickness finite and > 0";
        if (!(finite(p.density_kg_m3) && p.density_kg_m3 > 0))
            return "[inner] density finite and > 0";
        if (!(finite(p.planform.tipChord()) && p.planform.tipChord() > 0))
            return "[inner] tip chord finite and > 0";
        try {
            p.validate();
        } catch (const std::invalid_argument& e) {
            return std::string("the reader accepted an inner panel that validate() refuses: ") +
                   e.what();
        }
    }
    const double tip = w.innerPanels.back().planform.tipChord();
    if (!(std::abs(tip - w.outerPlate.planform.rootChord_m) <= 1e-6 * tip))
        return "the outer plate's root chord equals the inner panel's tip chord";
    return {};
}

inline std::string brokenInvariant(const TimeSignal& s, const char* what) {
    if (s.isNone()) return {};
    if (!(finite(s.amplitude) && finite(s.frequency_Hz) && s.frequency_Hz >= 0 &&
          finite(s.phase_rad) && finite(s.start_s) && s.start_s >= 0 && !std::isnan(s.end_s) &&
          s.end_s > s.start_s))
        return std::string(what) + ": finite amplitude, frequency >= 0, 0 <= start < end";
    return {};
}

inline std::string brokenInvariant(const ScenarioSpec& sp) {
    const std::string wing = brokenInvariant(sp.wing);
    if (!wing.empty()) return "model file: " + wing;
    if (!(finite(sp.duration_s) && sp.duration_s > 0)) return "duration_s finite and > 0";
    if (!(finite(sp.reportInterval_s) && sp.reportInterval_s > 0 &&
          sp.reportInterval_s <= sp.duration_s))
        return "0 < report_interval_s <= duration_s";
    const PlateModelOptions& o = sp.wing.outerPlate.options;
    if (!(sp.numModes >= 1 && sp.numModes <= o.spanwiseFunctions * o.chordwiseFunctions))
        return "1 <= modes <= the outer plate's basis size";
    if (!(finite(sp.dampingRatio) && sp.dampingRatio >= 0 && sp.dampingRatio < 10))
        return "0 <= damping_ratio < 10";
    if (!(finite(sp.integration.accuracy) && sp.integration.accuracy >= 1e-14 &&
          sp.integration.accuracy <= 1))
        return "1e-14 <= accuracy <= 1";
    if (!(finite(sp.integration.constraintTolerance) && sp.integration.constraintTolerance >= 0 &&
          sp.integration.constraintTolerance <= 1))
        return "0 <= constraint_tolerance <= 1";
    if (!(finite(sp.integration.maxStep_s) && sp.integration.maxStep_s >= 0))
        return "max_step_s finite and >= 0";
    if (!(sp.integration.spectralRadius >= 0 && sp.integration.spectralRadius <= 1))
        return "0 <= spectral_radius <= 1";
    try {
        sp.integration.validate();
    } catch (const std::invalid_argument& e) {
        return std::string("the integration options validate: ") + e.what();
    }
    for (int i = 0; i < 3; ++i)
        if (!finite(sp.gravity_m_s2[i])) return "gravity finite";
    if (sp.gravity && !(sp.gravity_m_s2.norm() > 0)) return "enabled gravity is non-zero";
    if (sp.hinges.size() != 2) return "two hinges (root, fold)";
    for (const ScenarioHinge& h : sp.hinges) {
        const HingeActuation& a = h.actuation;
        for (double v : {a.lockedAngle_rad, a.servoStiffness_N_m_rad, a.servoDamping_N_m_s_rad,
                         a.lowerStop_rad, a.upperStop_rad, a.stopStiffness_N_m_rad,
                         a.stopDissipation_s_rad, a.initialAngle_rad, a.initialRate_rad_s})
            if (!finite(v)) return "hinge " + h.name + ": finite parameters";
        if (a.hasStops && !(a.upperStop_rad > a.lowerStop_rad))
            return "hinge " + h.name + ": upper stop above lower stop";
        const auto& t = a.schedule.getTimes();
        for (std::size_t k = 0; k < t.size(); ++k)
            if (!finite(t[k]) || t[k] > sp.duration_s || (k > 0 && !(t[k] > t[k - 1])))
                return "hinge " + h.name + ": schedule times finite, increasing, within the run";
        const std::string torque = brokenInvariant(h.torque, "torque");
        if (!torque.empty()) return "hinge " + h.name + ": " + torque;
        if (a.mode == HingeActuation::Mode::Servo && !(a.servoStiffness_N_m_rad > 0))
            return "hinge " + h.name + ": servo stiffness > 0";
    }
    if (sp.hasModalLoad) {
        if (!(sp.modalLoadMode >= 0 && sp.modalLoadMode < sp.numModes))
            return "modal load on a retained mode";
        const std::string s = brokenInvariant(sp.modalLoad, "modal load");
        if (!s.empty()) return s;
    }
    if (sp.hasPointLoad) {
        const Planform& pf = sp.wing.outerPlate.planform;
        if (!pf.contains(sp.pointLoadPoint_m[0], sp.pointLoadPoint_m[1], 1e-9))
            return "point load inside the outer plate";
        if (!(finite(sp.pointLoadDirection.norm()) && sp.pointLoadDirection.norm() > 0))
            return "point load direction finite and non-zero";
        const std::string s = brokenInvariant(sp.pointLoad, "point load");
        if (!s.empty()) return s;
    }
    const ScenarioFrames& f = sp.frames;
    if (!(f.width_px >= 16 && f.width_px <= 4096 && f.height_px >= 16 && f.height_px <= 4096 &&
          f.antialiasing >= 1 && f.antialiasing <= 4))
        return "frame size and antialiasing in range";
    if (!(finite(f.fps) && f.fps > 0 && f.fps <= 240)) return "0 < fps <= 240";
    if (!(finite(f.colorRange_mm) && f.colorRange_mm >= 0)) return "color_range_mm >= 0";
    if (sp.initialDeflection != "rest" && sp.initialDeflection != "static")
        return "initial_deflection rest or static";
    return {};
}

/** Whether a refusal names a file: `fileName`, or (for errors in a file the
 * input refers to, such as a scenario's model file) an existing path before
 * the message's first ':'. */
inline bool namesAFile(const std::string& msg, const std::string& fileName) {
    if (msg.find(fileName) != std::string::npos) return true;
    const std::size_t colon = msg.find(':');
    if (colon == std::string::npos || colon == 0) return false;
    std::error_code ec;
    return std::filesystem::exists(msg.substr(0, colon), ec);
}

template <class Spec>
CheckResult check(const std::string& fileName, const std::function<Spec()>& read) {
    CheckResult r;
    try {
        const Spec spec = read();
        r.detail = brokenInvariant(spec);
        r.outcome = r.detail.empty() ? Outcome::Accepted : Outcome::Failure;
        if (!r.detail.empty()) r.detail = "accepted, but breaks an invariant: " + r.detail;
    } catch (const std::invalid_argument& e) {
        r.detail = e.what();
        r.outcome = Outcome::Refused;
        if (!namesAFile(r.detail, fileName)) {
            r.outcome = Outcome::Failure;
            r.detail = "std::invalid_argument whose message does not name the file '" + fileName +
                       "': " + r.detail;
        }
    } catch (const std::exception& e) {
        r.outcome = Outcome::Failure;
        r.detail = std::string("an exception other than std::invalid_argument (") +
                   typeid(e).name() + "): " + e.what();
    } catch (...) {
        r.outcome = Outcome::Failure;
        r.detail = "a non-std exception";
    }
    return r;
}

}  // namespace detail

/** flexfold::parsePlateModelText(text, fileName). */
inline CheckResult checkModelText(const std::string& text, const std::string& fileName) {
    return detail::check<PlateModelSpec>(fileName,
                                         [&] { return parsePlateModelText(text, fileName); });
}

/** flexfold::parseFoldingWingText(text, fileName). */
inline CheckResult checkWingText(const std::string& text, const std::string& fileName) {
    return detail::check<FoldingWingFileSpec>(fileName,
                                              [&] { return parseFoldingWingText(text, fileName); });
}

/** flexfold::parseScenarioText(text, fileName, baseDir); relative model
 * paths resolve against baseDir. */
inline CheckResult checkScenarioText(const std::string& text, const std::string& fileName,
                                     const std::string& baseDir) {
    return detail::check<ScenarioSpec>(fileName,
                                       [&] { return parseScenarioText(text, fileName, baseDir); });
}

}  // namespace fuzz
}  // namespace flexfold
