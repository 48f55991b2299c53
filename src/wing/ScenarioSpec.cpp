#include "flexfold/wing/ScenarioSpec.h"

#include "io/internal/TomlRead.h"
#include "util/Require.h"
#include "wing/internal/IntegratorTable.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace flexfold {

using namespace SimTK;
using internal::Range;
using internal::TableReader;

namespace {

const double kDeg = SimTK::Pi / 180.0;
/** At most this many [[supports]] (and as many [[springs]]) in a file. */
const std::size_t kMaxScenarioAttachments = 64;

using internal::formatNumber;

using internal::checkKeysAndAngleUnits;
using internal::readNumberArray;

std::string dirName(const std::string& path) {
    const std::filesystem::path p(path);
    return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

TimeSignal readSignal(const toml::table& root, const std::string& file, const std::string& path,
                      const std::string& amplitudeKey, const std::string& unit,
                      const std::vector<std::string>& otherKeys = {}) {
    TimeSignal s;
    TableReader r(root, file, path);
    std::vector<std::string> keys = {"kind",      amplitudeKey, "frequency_Hz",
                                     "phase_deg", "start_s",    "end_s"};
    keys.insert(keys.end(), otherKeys.begin(), otherKeys.end());
    checkKeysAndAngleUnits(root, r, keys);
    const std::string kind = r.getString("kind", {"none", "constant", "sine"});
    s.kind = kind == "none"       ? TimeSignal::Kind::None
             : kind == "constant" ? TimeSignal::Kind::Constant
                                  : TimeSignal::Kind::Sine;
    if (s.kind == TimeSignal::Kind::None) return s;
    s.amplitude = r.getDouble(amplitudeKey, Range::any(), unit);
    if (s.kind == TimeSignal::Kind::Sine) {
        s.frequency_Hz = r.getDouble("frequency_Hz", Range::nonNegative(), "Hz");
        s.phase_rad = r.getDouble("phase_deg", 0.0, Range::closed(-360, 360), "deg") * kDeg;
    } else {
        if (r.has("frequency_Hz")) r.fail("frequency_Hz", "only for kind = \"sine\"");
        if (r.has("phase_deg")) r.fail("phase_deg", "only for kind = \"sine\"");
    }
    s.start_s = r.getDouble("start_s", 0.0, Range::nonNegative(), "s");
    s.end_s =
        r.getDouble("end_s", std::numeric_limits<double>::infinity(), Range::nonNegative(), "s");
    if (r.has("end_s") && !(s.end_s > s.start_s))
        r.fail("end_s", "must be after start_s = " + formatNumber(s.start_s) + " s");
    return s;
}

ScenarioHinge readHinge(const toml::table& root, const std::string& file, const std::string& name,
                        double duration) {
    ScenarioHinge h;
    h.name = name;
    const std::string path = "hinges." + name;
    TableReader r = TableReader::optional(root, file, path);
    checkKeysAndAngleUnits(root, r,
                           {"mode", "angle_deg", "rate_deg_s", "times_s", "angles_deg", "profile",
                            "stiffness_N_m_rad", "damping_N_m_s_rad", "torque", "stops"});
    HingeActuation& a = h.actuation;
    const std::string mode = r.getString("mode", toString(a.mode), hingeModeNames());
    const Range angleRange = Range::closed(-180, 180);
    auto forbid = [&](const std::string& key, const std::string& why) {
        if (r.has(key)) r.fail(key, why);
    };
    if (mode == "free") {
        a.mode = HingeActuation::Mode::Free;
        a.initialAngle_rad = r.getDouble("angle_deg", 0.0, angleRange, "deg") * kDeg;
        a.initialRate_rad_s = r.getDouble("rate_deg_s", 0.0, Range::any(), "deg/s") * kDeg;
        for (const char* k :
             {"times_s", "angles_deg", "profile", "stiffness_N_m_rad", "damping_N_m_s_rad"})
            forbid(k,
                   "not used by mode = \"free\" (allowed: angle_deg, rate_deg_s, torque, stops)");
    } else if (mode == "locked") {
        a.mode = HingeActuation::Mode::Locked;
        a.lockedAngle_rad = r.getDouble("angle_deg", 0.0, angleRange, "deg") * kDeg;
        for (const char* k : {"rate_deg_s", "times_s", "angles_deg", "profile", "stiffness_N_m_rad",
                              "damping_N_m_s_rad", "torque"})
            forbid(k, "not used by mode = \"locked\" (allowed: angle_deg, stops)");
    } else {
        a.mode = hingeModeFromString(mode);
        forbid("rate_deg_s", "not used by mode = \"" + mode + "\" (the schedule gives the rate)");
        const AngleSchedule::Profile prof = angleProfileFromString(
            r.getString("profile", toString(AngleSchedule().getProfile()), angleProfileNames()));
        if (r.has("times_s") || r.has("angles_deg")) {
            if (r.has("angle_deg"))
                r.fail("angle_deg", "give either angle_deg (a constant) or times_s + angles_deg");
            const std::vector<double> t =
                readNumberArray(root, r, "times_s", Range::nonNegative(), "s", 1, 1000);
            std::vector<double> q =
                readNumberArray(root, r, "angles_deg", angleRange, "deg", t.size(), t.size());
            for (size_t k = 1; k < t.size(); ++k)
                if (!(t[k] > t[k - 1]))
                    r.fail("times_s",
                           "times must increase strictly (element " + std::to_string(k + 1) + ")");
            if (t.back() > duration)
                r.fail("times_s", "the last waypoint " + formatNumber(t.back()) +
                                      " s is after the end of the run (duration_s = " +
                                      formatNumber(duration) + " s)");
            for (double& x : q) x *= kDeg;
            a.schedule = AngleSchedule(t, q, prof);
        } else {
            a.schedule =
                AngleSchedule::constant(r.getDouble("angle_deg", 0.0, angleRange, "deg") * kDeg);
        }
        if (a.mode == HingeActuation::Mode::Servo) {
            a.servoStiffness_N_m_rad =
                r.getDouble("stiffness_N_m_rad", Range::positive(), "N m/rad");
            a.servoDamping_N_m_s_rad =
                r.getDouble("damping_N_m_s_rad", 0.0, Range::nonNegative(), "N m s/rad");
        } else {
            forbid("stiffness_N_m_rad", "only for mode = \"servo\"");
            forbid("damping_N_m_s_rad", "only for mode = \"servo\"");
            forbid("torque",
                   "a torque on a prescribed hinge has no effect (only free and servo hinges)");
        }
    }
    if (r.has("torque"))
        h.torque = readSignal(root, file, path + ".torque", "amplitude_N_m", "N m");
    if (r.has("stops")) {
        TableReader s(root, file, path + ".stops");
        checkKeysAndAngleUnits(
            root, s, {"lower_deg", "upper_deg", "stiffness_N_m_rad", "dissipation_s_rad"});
        a.hasStops = true;
        a.lowerStop_rad = s.getDouble("lower_deg", angleRange, "deg") * kDeg;
        a.upperStop_rad = s.getDouble("upper_deg", angleRange, "deg") * kDeg;
        if (!(a.upperStop_rad > a.lowerStop_rad)) s.fail("upper_deg", "must be above lower_deg");
        a.stopStiffness_N_m_rad =
            s.getDouble("stiffness_N_m_rad", 1e3, Range::positive(), "N m/rad");
        a.stopDissipation_s_rad =
            s.getDouble("dissipation_s_rad", 1.0, Range::nonNegative(), "s/rad");
        // Consistency: the schedule (or the locked / initial angle) lies within the stops.
        double lo, hi;
        std::string what;
        switch (a.mode) {
            case HingeActuation::Mode::Free:
                lo = hi = a.initialAngle_rad;
                what = "angle_deg";
                break;
            case HingeActuation::Mode::Locked:
                lo = hi = a.lockedAngle_rad;
                what = "angle_deg";
                break;
            default:
                lo = a.schedule.getMinAngle();
                hi = a.schedule.getMaxAngle();
                what = r.has("angles_deg") ? "angles_deg" : "angle_deg";
        }
        if (lo < a.lowerStop_rad - 1e-12 || hi > a.upperStop_rad + 1e-12) {
            const std::string msg =
                "the angle range [" + formatNumber(lo / kDeg) + ", " + formatNumber(hi / kDeg) +
                "] deg is outside the hinge stops [" + formatNumber(a.lowerStop_rad / kDeg) + ", " +
                formatNumber(a.upperStop_rad / kDeg) + "] deg of [" + path + ".stops]";
            if (r.has(what)) r.fail(what, msg);
            throw std::invalid_argument(file + ": [" + path + "] " + msg);
        }
    }
    return h;
}

}  // namespace

IntegrationOptions defaultScenarioIntegration() {
    IntegrationOptions o = IntegrationOptions::forMethod("auto");
    o.interpolateReports = false;
    return o;
}

namespace internal {

void readIntegratorTable(const toml::table& root, const std::string& file, double duration_s,
                         IntegrationOptions& integration, double& maxEnergyGrowth) {
    TableReader r = TableReader::optional(root, file, "integrator");
    r.checkKeys({"method", "accuracy", "constraint_tolerance", "max_step_s", "spectral_radius",
                 "interpolate_reports", "max_energy_growth"});
    IntegrationOptions& o = integration;
    // A method starts from its defaults; without one, the given options go on.
    // Interpolated reports are a setting of the run's output, not of the
    // method: they carry over.
    if (r.has("method")) {
        const bool interpolate = o.interpolateReports;
        o = IntegrationOptions::forMethod(
            r.getString("method", o.method, integrationMethodNames()));
        o.interpolateReports = interpolate;
    }
    o.accuracy = r.getDouble("accuracy", o.accuracy, Range{1e-14, 1.0, false, true}, "");
    o.constraintTolerance = r.getDouble("constraint_tolerance", o.constraintTolerance,
                                        Range{0.0, 1.0, false, true}, "");
    o.maxStep_s = r.getDouble("max_step_s", o.maxStep_s, Range::nonNegative(), "s");
    if (o.maxStep_s > duration_s)
        r.fail("max_step_s", "longer than the run; allowed: 0 (unlimited) or <= duration_s = " +
                                 formatNumber(duration_s) + " s");
    if (r.has("spectral_radius") && o.method != "generalized-alpha" && o.method != "auto")
        r.fail("spectral_radius", "applies to method = \"generalized-alpha\" or \"auto\" only (method is \"" +
                                      o.method + "\")");
    o.spectralRadius =
        r.getDouble("spectral_radius", o.spectralRadius, Range::closed(0.0, 1.0), "");
    o.interpolateReports = r.getBool("interpolate_reports", o.interpolateReports);
    maxEnergyGrowth =
        r.getDouble("max_energy_growth", maxEnergyGrowth, Range::closed(0.0, 1e6), "");
}

}  // namespace internal

namespace {

ScenarioSpec readScenarioDocument(const toml::table& root, const std::string& file,
                                  const std::string& baseDir) {
    ScenarioSpec sp;
    sp.fileName = file;
    TableReader top(root, file, "");
    checkKeysAndAngleUnits(
        root, top,
        {"description", "model", "fidelity", "modes", "damping_ratio", "duration_s",
         "report_interval_s", "initial_deflection", "integrator", "gravity", "hinges", "loads",
         "supports", "springs", "output", "frames"});
    sp.description = top.getFreeString("description", "");
    if (!top.has("model"))
        throw std::invalid_argument(file +
                                    ": missing required key 'model' (the folding-wing model file, "
                                    "relative to the scenario file's folder)");
    const std::string model = top.getFreeString("model", "");
    if (model.empty()) top.fail("model", "empty; expected the path of a folding-wing model file");
    const std::filesystem::path mp(model);
    sp.modelFile = mp.is_absolute()
                       ? model
                       : (std::filesystem::path(baseDir) / mp).lexically_normal().string();
    if (const std::string why = internal::inputFileProblem(sp.modelFile); !why.empty())
        top.fail("model", "the model file '" + sp.modelFile + "' " + why);
    sp.fidelity = fidelityFromString(
        top.getString("fidelity", "nonlinear", {"rigid", "linear", "nonlinear"}));
    sp.numModes = top.getInt("modes", 6, 1, kMaxPlateModes);
    sp.dampingRatio = top.getDouble("damping_ratio", 0.0, Range{0.0, 10.0, false, true}, "");
    sp.duration_s = top.getDouble("duration_s", Range::positive(), "s");
    sp.reportInterval_s =
        top.getDouble("report_interval_s", std::min(0.01, sp.duration_s), Range::positive(), "s");
    if (sp.reportInterval_s > sp.duration_s)
        top.fail("report_interval_s", "longer than the run; allowed: <= duration_s = " +
                                          formatNumber(sp.duration_s) + " s");
    sp.initialDeflection = top.getString("initial_deflection", "rest", {"rest", "static"});

    // The model file (its own errors name the model file).
    sp.wing = loadFoldingWingFile(sp.modelFile);
    {
        const PlateModelOptions& o = sp.wing.outerPlate.options;
        const int basis = o.spanwiseFunctions * o.chordwiseFunctions;
        const int maxModes = std::min(basis, kMaxPlateModes);
        if (sp.numModes > maxModes)
            top.fail("modes", "more than the " + std::to_string(maxModes) +
                                  " Ritz modes of the outer plate's basis (" +
                                  std::to_string(o.spanwiseFunctions) + " x " +
                                  std::to_string(o.chordwiseFunctions) + " in " + sp.modelFile +
                                  "); allowed: 1.." + std::to_string(maxModes));
    }

    {
        const ScenarioSpec defaults;
        sp.integration = defaults.integration;
        sp.maxEnergyGrowth = defaults.maxEnergyGrowth;
        internal::readIntegratorTable(root, file, sp.duration_s, sp.integration,
                                      sp.maxEnergyGrowth);
    }
    {
        TableReader r = TableReader::optional(root, file, "gravity");
        r.checkKeys({"enabled", "acceleration_m_s2"});
        sp.gravity = r.getBool("enabled", false);
        if (r.has("acceleration_m_s2")) {
            const std::vector<double> g =
                readNumberArray(root, r, "acceleration_m_s2", Range::any(), "m/s^2", 3, 3);
            sp.gravity_m_s2 = Vec3(g[0], g[1], g[2]);
            if (sp.gravity && !(sp.gravity_m_s2.norm() > 0))
                r.fail("acceleration_m_s2", "zero; give a non-zero vector or set enabled = false");
        }
    }
    if (sp.initialDeflection == "static" && !sp.gravity)
        top.fail("initial_deflection",
                 "\"static\" needs gravity ([gravity] enabled = true); without it use \"rest\"");
    {
        TableReader h = TableReader::optional(root, file, "hinges");
        h.checkKeys({"root", "fold"});
        sp.hinges.push_back(readHinge(root, file, "root", sp.duration_s));
        sp.hinges.push_back(readHinge(root, file, "fold", sp.duration_s));
    }
    {
        TableReader l = TableReader::optional(root, file, "loads");
        l.checkKeys({"modal", "point"});
        if (l.has("modal")) {
            TableReader r(root, file, "loads.modal");
            checkKeysAndAngleUnits(
                root, r,
                {"mode", "kind", "amplitude", "frequency_Hz", "phase_deg", "start_s", "end_s"});
            sp.hasModalLoad = true;
            sp.modalLoadMode = r.getInt("mode", 1, 1, sp.numModes) - 1;
            // The signal's keys are read by readSignal; this reader only checks them.
            sp.modalLoad = readSignal(root, file, "loads.modal", "amplitude",
                                      "N m per unit modal amplitude", {"mode"});
        }
        if (l.has("point")) {
            TableReader r(root, file, "loads.point");
            checkKeysAndAngleUnits(root, r,
                                   {"x_m", "y_m", "direction", "frame", "kind", "amplitude_N",
                                    "frequency_Hz", "phase_deg", "start_s", "end_s"});
            sp.hasPointLoad = true;
            const Planform pf = sp.wing.outerPlate.planform;
            const double x = r.getDouble("x_m", Range::closed(0, pf.span_m), "m");
            const double y = r.getDouble("y_m", Range::any(), "m");
            if (!pf.contains(x, y, 1e-9))
                r.fail("y_m", "the point (" + formatNumber(x) + ", " + formatNumber(y) +
                                  ") m is outside the outer plate (at x = " + formatNumber(x) +
                                  " m the chord runs from y = " + formatNumber(pf.leadingEdgeY(x)) +
                                  " to " + formatNumber(pf.trailingEdgeY(x)) + " m)");
            sp.pointLoadPoint_m = Vec2(x, y);
            const std::vector<double> d =
                r.has("direction") ? readNumberArray(root, r, "direction", Range::any(), "", 3, 3)
                                   : std::vector<double>{0, 0, 1};
            sp.pointLoadDirection = Vec3(d[0], d[1], d[2]);
            if (!(sp.pointLoadDirection.norm() > 0))
                r.fail("direction", "zero; give a non-zero vector");
            sp.pointLoadInGround = r.getString("frame", "plate", {"plate", "ground"}) == "ground";
            sp.pointLoad = readSignal(root, file, "loads.point", "amplitude_N", "N",
                                      {"x_m", "y_m", "direction", "frame"});
        }
    }
    {
        const Planform pf = sp.wing.outerPlate.planform;
        const std::vector<std::string> bodies = {"ground", "inner"};
        auto body = [&](TableReader& r, const std::string& key) {
            return r.getString(key, "ground", bodies) == "inner" ? ScenarioBody::Inner
                                                                 : ScenarioBody::Ground;
        };
        auto vec3 = [&](TableReader& r, const std::string& key, const std::string& unit) {
            const std::vector<double> v = readNumberArray(root, r, key, Range::any(), unit, 3, 3);
            return Vec3(v[0], v[1], v[2]);
        };
        for (TableReader& r : top.getTableArray("supports", kMaxScenarioAttachments)) {
            checkKeysAndAngleUnits(root, r,
                                   {"x_m", "y_m", "kind", "on", "station_m", "normal", "height_m"});
            ScenarioSupport s;
            const auto p = internal::readPlatePoint(r, pf, "a support");
            s.x_m = p.first;
            s.y_m = p.second;
            s.ball = r.getString("kind", {"point-in-plane", "ball"}) == "ball";
            s.on = body(r, "on");
            if (s.ball) {
                for (const char* k : {"normal", "height_m"})
                    if (r.has(k)) r.fail(k, "only for kind = \"point-in-plane\"");
                s.station_m = vec3(r, "station_m", "m");
            } else {
                if (r.has("station_m")) r.fail("station_m", "only for kind = \"ball\"");
                const Vec3 n = vec3(r, "normal", "");
                if (!(n.norm() > 0)) r.fail("normal", "zero; give a non-zero vector");
                s.normal = n / n.norm();
                s.height_m = r.getDouble("height_m", 0.0, Range::any(), "m");
            }
            sp.supports.push_back(s);
        }
        for (TableReader& r : top.getTableArray("springs", kMaxScenarioAttachments)) {
            checkKeysAndAngleUnits(root, r,
                                   {"x_m", "y_m", "to", "station_m", "stiffness_N_m",
                                    "rest_length_m", "damping_N_s_m"});
            ScenarioSpring s;
            const auto p = internal::readPlatePoint(r, pf, "");
            s.x_m = p.first;
            s.y_m = p.second;
            s.to = body(r, "to");
            s.station_m = vec3(r, "station_m", "m");
            s.stiffness_N_m = r.getDouble("stiffness_N_m", Range::nonNegative(), "N/m");
            s.restLength_m = r.getDouble("rest_length_m", 0.0, Range::nonNegative(), "m");
            s.damping_N_s_m = r.getDouble("damping_N_s_m", 0.0, Range::nonNegative(), "N s/m");
            if (!(s.stiffness_N_m > 0) && !(s.damping_N_s_m > 0))
                r.fail("stiffness_N_m",
                       "a spring with no stiffness and no damping does nothing; "
                       "allowed: stiffness_N_m > 0 or damping_N_s_m > 0");
            sp.springs.push_back(s);
        }
    }
    {
        TableReader r = TableReader::optional(root, file, "output");
        r.checkKeys({"csv"});
        sp.writeCsv = r.getBool("csv", true);
    }
    {
        TableReader r = TableReader::optional(root, file, "frames");
        r.checkKeys({"enabled", "width_px", "height_px", "antialiasing", "fps", "camera",
                     "automatic_view", "color_range_mm", "color_map", "time_caption",
                     "deformation_scale"});
        ScenarioFrames& f = sp.frames;
        f.enabled = r.getBool("enabled", true);
        f.width_px = r.getInt("width_px", 640, 16, 4096);
        f.height_px = r.getInt("height_px", 480, 16, 4096);
        f.antialiasing = r.getInt("antialiasing", 2, 1, 4);
        f.fps = r.getDouble("fps", 20.0, Range{0.0, 240.0, true, false}, "1/s");
        if (f.enabled && 1.0 / f.fps > sp.duration_s)
            r.fail("fps", "the frame interval 1/fps = " + formatNumber(1.0 / f.fps) +
                              " s is longer than the run (duration_s = " +
                              formatNumber(sp.duration_s) + " s)");
        f.camera =
            r.getString("camera", "fold",
                        {"fold", "isometric", "front", "side", "top", "on-plate", "follow-plate"});
        f.automaticView =
            r.getString("automatic_view", "frozen", {"frozen", "growing", "every-frame"});
        f.deformationScale =
            r.getDouble("deformation_scale", 1.0, Range{0.0, 1e6, true, false}, "");
        f.colorRange_mm = r.getDouble("color_range_mm", 0.0, Range::nonNegative(), "mm");
        f.colorMap = r.getString("color_map", "coolwarm", {"coolwarm", "bluewhitered", "viridis"});
        f.timeCaption = r.getBool("time_caption", true);
    }
    return sp;
}

}  // namespace

ScenarioSpec loadScenarioFile(const std::string& path) {
    return readScenarioDocument(internal::parseTomlFile(path), path, dirName(path));
}

ScenarioSpec parseScenarioText(const std::string& text, const std::string& fileName,
                               const std::string& baseDir) {
    return readScenarioDocument(internal::parseTomlString(text, fileName), fileName, baseDir);
}

const char* toString(ScenarioBody b) {
    return b == ScenarioBody::Inner ? "inner" : "ground";
}

Transform scenarioWingPlacement() {
    return Transform(Rotation(Pi, XAxis), Vec3(0));
}

}  // namespace flexfold
