#include "flexfold/wing/Scenario.h"
#include "flexfold/util/AtomicWrite.h"

#include "io/internal/TomlRead.h"
#include "util/Require.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace flexfold {

using namespace SimTK;
using internal::Range;
using internal::TableReader;

namespace {

const double kDeg = SimTK::Pi / 180.0;

std::string num(double v) {
    return internal::formatNumber(v);
}

using internal::checkKeysAndAngleUnits;
using internal::readNumberArray;

std::string dirName(const std::string& path) {
    const std::filesystem::path p(path);
    return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

// ------------------------------------------------------------- wing file --

FoldingWingFileSpec readWingDocument(const toml::table& root, const std::string& file) {
    TableReader top(root, file, "");
    top.checkKeys({"description", "inner", "outer"});
    FoldingWingFileSpec w;
    w.description = top.getFreeString("description", "");
    {
        TableReader o(root, file, "outer");
        o.checkKeys({"planform", "material", "basis"});
    }
    w.outerPlate = internal::readPlateModelSpec(root, file, "outer");

    TableReader r(root, file, "inner");
    const std::vector<std::string> keys = {
        "span_m",      "root_chord_m", "leading_edge_sweep_deg", "trailing_edge_sweep_deg",
        "tip_chord_m", "thickness_m",  "density_kg_m3"};
    checkKeysAndAngleUnits(root, r, keys);
    RigidPanel p;
    p.planform.span_m = r.getDouble("span_m", Range::positive(), "m");
    p.planform.rootChord_m = r.getDouble("root_chord_m", Range::positive(), "m");
    p.planform.leadingEdgeSweep_rad =
        r.getDouble("leading_edge_sweep_deg", 0.0, Range::open(-90, 90), "deg") * kDeg;
    if (r.has("tip_chord_m") && r.has("trailing_edge_sweep_deg"))
        r.fail("tip_chord_m", "give either tip_chord_m or trailing_edge_sweep_deg, not both");
    if (r.has("tip_chord_m")) {
        const double tip = r.getDouble("tip_chord_m", Range::positive(), "m");
        p.planform = Planform::fromTipChord(p.planform.span_m, p.planform.rootChord_m, tip,
                                            p.planform.leadingEdgeSweep_rad);
    } else {
        p.planform.trailingEdgeSweep_rad =
            r.getDouble("trailing_edge_sweep_deg", 0.0, Range::open(-90, 90), "deg") * kDeg;
    }
    // The paper does not give the inner plate's thickness and density: the outer plate's by
    // default.
    p.thickness_m =
        r.getDouble("thickness_m", w.outerPlate.material.thickness_m, Range::positive(), "m");
    p.density_kg_m3 = r.getDouble("density_kg_m3", w.outerPlate.material.density_kg_m3,
                                  Range::positive(), "kg/m^3");
    try {
        p.validate();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(file + ": [inner] " + e.what());
    }
    const double tip = p.planform.tipChord(), outerRoot = w.outerPlate.planform.rootChord_m;
    if (std::abs(tip - outerRoot) > 1e-6 * tip)
        throw std::invalid_argument(
            file + ": [outer.planform] root_chord_m = " + num(outerRoot) +
            ": must equal the inner panel's tip chord " + num(tip) +
            " m (to 1e-6 relative), so that the panels meet along the whole fold hinge");
    w.innerPanels.push_back(p);
    return w;
}

// --------------------------------------------------------- scenario file --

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
        r.fail("end_s", "must be after start_s = " + num(s.start_s) + " s");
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
    const std::string mode = r.getString("mode", "free", {"free", "locked", "prescribed", "servo"});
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
        a.mode =
            mode == "prescribed" ? HingeActuation::Mode::Prescribed : HingeActuation::Mode::Servo;
        forbid("rate_deg_s", "not used by mode = \"" + mode + "\" (the schedule gives the rate)");
        const std::string profile = r.getString("profile", "quintic", {"quintic", "cosine"});
        const AngleSchedule::Profile prof =
            profile == "quintic" ? AngleSchedule::Profile::Quintic : AngleSchedule::Profile::Cosine;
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
                r.fail("times_s",
                       "the last waypoint " + num(t.back()) +
                           " s is after the end of the run (duration_s = " + num(duration) + " s)");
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
            const std::string msg = "the angle range [" + num(lo / kDeg) + ", " + num(hi / kDeg) +
                                    "] deg is outside the hinge stops [" +
                                    num(a.lowerStop_rad / kDeg) + ", " +
                                    num(a.upperStop_rad / kDeg) + "] deg of [" + path + ".stops]";
            if (r.has(what)) r.fail(what, msg);
            throw std::invalid_argument(file + ": [" + path + "] " + msg);
        }
    }
    return h;
}

ScenarioSpec readScenarioDocument(const toml::table& root, const std::string& file,
                                  const std::string& baseDir) {
    ScenarioSpec sp;
    sp.fileName = file;
    TableReader top(root, file, "");
    checkKeysAndAngleUnits(root, top,
                           {"description", "model", "fidelity", "modes", "damping_ratio",
                            "duration_s", "report_interval_s", "initial_deflection", "integrator",
                            "gravity", "hinges", "loads", "output", "frames"});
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
        top.fail("report_interval_s",
                 "longer than the run; allowed: <= duration_s = " + num(sp.duration_s) + " s");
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
        TableReader r = TableReader::optional(root, file, "integrator");
        r.checkKeys(
            {"method", "accuracy", "constraint_tolerance", "max_step_s", "max_energy_growth"});
        sp.integrator = r.getString("method", "rk-merson",
                                    {"rk-merson", "rk3", "rk-feldberg", "cpodes", "verlet"});
        sp.accuracy = r.getDouble("accuracy", 1e-6, Range{1e-14, 1.0, false, true}, "");
        sp.constraintTolerance =
            r.getDouble("constraint_tolerance", 0.0, Range{0.0, 1.0, false, true}, "");
        sp.maxStep_s = r.getDouble("max_step_s", 0.0, Range::nonNegative(), "s");
        if (sp.maxStep_s > sp.duration_s)
            r.fail("max_step_s", "longer than the run; allowed: 0 (unlimited) or <= duration_s = " +
                                     num(sp.duration_s) + " s");
        sp.maxEnergyGrowth = r.getDouble("max_energy_growth", 0.5, Range::closed(0.0, 1e6), "");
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
                r.fail("y_m", "the point (" + num(x) + ", " + num(y) +
                                  ") m is outside the outer plate (at x = " + num(x) +
                                  " m the chord runs from y = " + num(pf.leadingEdgeY(x)) + " to " +
                                  num(pf.trailingEdgeY(x)) + " m)");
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
        TableReader r = TableReader::optional(root, file, "output");
        r.checkKeys({"csv"});
        sp.writeCsv = r.getBool("csv", true);
    }
    {
        TableReader r = TableReader::optional(root, file, "frames");
        r.checkKeys({"enabled", "width_px", "height_px", "antialiasing", "fps", "camera",
                     "color_range_mm", "color_map", "time_caption"});
        ScenarioFrames& f = sp.frames;
        f.enabled = r.getBool("enabled", true);
        f.width_px = r.getInt("width_px", 640, 16, 4096);
        f.height_px = r.getInt("height_px", 480, 16, 4096);
        f.antialiasing = r.getInt("antialiasing", 2, 1, 4);
        f.fps = r.getDouble("fps", 20.0, Range{0.0, 240.0, true, false}, "1/s");
        if (f.enabled && 1.0 / f.fps > sp.duration_s)
            r.fail("fps", "the frame interval 1/fps = " + num(1.0 / f.fps) +
                              " s is longer than the run (duration_s = " + num(sp.duration_s) +
                              " s)");
        f.camera = r.getString("camera", "fold", {"fold", "isometric", "front", "side", "top"});
        f.colorRange_mm = r.getDouble("color_range_mm", 0.0, Range::nonNegative(), "mm");
        f.colorMap = r.getString("color_map", "coolwarm", {"coolwarm", "bluewhitered", "viridis"});
        f.timeCaption = r.getBool("time_caption", true);
    }
    return sp;
}

std::string jsonString(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        switch (c) {
            case '"':
                o += "\\\"";
                break;
            case '\\':
                o += "\\\\";
                break;
            case '\n':
                o += "\\n";
                break;
            case '\t':
                o += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char b[8];
                    std::snprintf(b, sizeof b, "\\u%04x", c);
                    o += b;
                } else {
                    o += c;
                }
        }
    }
    return o + "\"";
}

std::string jsonNumber(double v) {
    if (!std::isfinite(v)) return "null";
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

}  // namespace

// ============================================================= public API ==

FoldingWingGeometry FoldingWingFileSpec::makeGeometry() const {
    FoldingWingGeometry g;
    g.innerPanels = innerPanels;
    g.outerPlate =
        std::make_shared<PlateModel>(outerPlate.planform, outerPlate.material, outerPlate.options);
    g.validate();
    return g;
}

FoldingWingFileSpec loadFoldingWingFile(const std::string& path) {
    return readWingDocument(internal::parseTomlFile(path), path);
}

FoldingWingFileSpec parseFoldingWingText(const std::string& text, const std::string& fileName) {
    return readWingDocument(internal::parseTomlString(text, fileName), fileName);
}

ScenarioSpec loadScenarioFile(const std::string& path) {
    return readScenarioDocument(internal::parseTomlFile(path), path, dirName(path));
}

ScenarioSpec parseScenarioText(const std::string& text, const std::string& fileName,
                               const std::string& baseDir) {
    return readScenarioDocument(internal::parseTomlString(text, fileName), fileName, baseDir);
}

double TimeSignal::operator()(double t) const {
    if (kind == Kind::None || t < start_s || t > end_s) return 0;
    if (kind == Kind::Constant) return amplitude;
    return amplitude * std::sin(2 * Pi * frequency_Hz * t + phase_rad);
}

TimeFunction TimeSignal::toFunction() const {
    if (kind == Kind::None) return TimeFunction();
    const TimeSignal copy = *this;
    return [copy](double t) { return copy(t); };
}

Transform scenarioWingPlacement() {
    return Transform(Rotation(Pi, XAxis), Vec3(0));
}

std::string ScenarioResult::toJson(const ScenarioSpec& spec) const {
    std::ostringstream o;
    const double rel = energyScale_J > 0 ? energyResidual_J / energyScale_J : 0.0;
    o << "{\n";
    o << "  \"complete\": " << (complete ? "true" : "false") << ",\n";
    if (!complete) o << "  \"failure\": " << jsonString(failure) << ",\n";
    o << "  \"scenario\": " << jsonString(spec.fileName) << ",\n";
    o << "  \"description\": " << jsonString(spec.description) << ",\n";
    o << "  \"model\": " << jsonString(spec.modelFile) << ",\n";
    o << "  \"fidelity\": " << jsonString(toString(spec.fidelity)) << ",\n";
    o << "  \"modes\": " << spec.numModes << ",\n";
    o << "  \"damping_ratio\": " << jsonNumber(spec.dampingRatio) << ",\n";
    o << "  \"duration_s\": " << jsonNumber(spec.duration_s) << ",\n";
    o << "  \"end_time_s\": " << jsonNumber(endTime_s) << ",\n";
    o << "  \"integrator\": " << jsonString(spec.integrator) << ",\n";
    o << "  \"accuracy\": " << jsonNumber(spec.accuracy) << ",\n";
    o << "  \"steps\": " << steps << ",\n";
    o << "  \"rows\": " << rows << ",\n";
    o << "  \"wall_time_s\": " << jsonNumber(wallTime_s) << ",\n";
    o << "  \"max_abs_tip_deflection_m\": " << jsonNumber(maxAbsTipDeflection_m) << ",\n";
    o << "  \"time_of_max_tip_deflection_s\": " << jsonNumber(timeOfMaxTipDeflection_s) << ",\n";
    o << "  \"final_tip_deflection_m\": " << jsonNumber(finalTipDeflection_m) << ",\n";
    o << "  \"final_angles_deg\": [";
    for (size_t i = 0; i < finalAngles_deg.size(); ++i)
        o << (i ? ", " : "") << jsonNumber(finalAngles_deg[i]);
    o << "],\n";
    o << "  \"energy\": {\n";
    o << "    \"initial_J\": " << jsonNumber(initialEnergy_J) << ",\n";
    o << "    \"final_J\": " << jsonNumber(finalEnergy_J) << ",\n";
    o << "    \"actuator_work_J\": " << jsonNumber(actuatorWork_J) << ",\n";
    o << "    \"load_work_J\": " << jsonNumber(loadWork_J) << ",\n";
    o << "    \"damping_loss_J\": " << jsonNumber(dampingLoss_J) << ",\n";
    o << "    \"residual_J\": " << jsonNumber(energyResidual_J) << ",\n";
    o << "    \"scale_J\": " << jsonNumber(energyScale_J) << ",\n";
    o << "    \"relative_residual\": " << jsonNumber(rel) << "\n";
    o << "  }\n";
    o << "}\n";
    return o.str();
}

// ================================================================= runner ==

namespace {

/** Why a run stops early, thrown from the recorder. */
struct RunStopped : std::runtime_error {
    double t;
    RunStopped(const std::string& why, double time) : std::runtime_error(why), t(time) {}
};

struct RunData {
    const ScenarioSpec* spec = nullptr;
    const MultibodySystem* system = nullptr;
    const FoldingWing* wing = nullptr;
    int rowEvery = 1;               // a CSV row every rowEvery samples
    double maxConstraintError = 0;  // [m]; 0: no check
    double sampleInterval = 0;
    std::vector<double> omega;  // Ritz ω of the retained modes
    // Run state.
    std::ostream* progress = nullptr;
    const volatile std::sig_atomic_t* interrupt = nullptr;
    std::chrono::steady_clock::time_point wallStart;
    long samples = 0;
    double lastT = -1;
    // Work integrals by Simpson's rule over pairs of sample intervals (exact
    // for cubics; the unequal-interval form), with the trapezoid over a
    // trailing unpaired interval when a value is read between pairs.
    struct Integral {
        double t0 = 0, f0 = 0, t1 = 0, f1 = 0;  // the pair's start, and its middle (if pending)
        bool pending = false;
        double done = 0;   // integral up to t0
        double value = 0;  // integral up to the latest sample
        void start(double t, double f) {
            t0 = t;
            f0 = f;
            pending = false;
            done = value = 0;
        }
        void add(double t, double f) {
            if (!pending) {
                t1 = t;
                f1 = f;
                pending = true;
                value = done + 0.5 * (t1 - t0) * (f0 + f1);
                return;
            }
            const double h0 = t1 - t0, h1 = t - t1;
            done +=
                (h0 + h1) / 6 *
                ((2 - h1 / h0) * f0 + (h0 + h1) * (h0 + h1) / (h0 * h1) * f1 + (2 - h0 / h1) * f);
            t0 = t;
            f0 = f;
            pending = false;
            value = done;
        }
    };
    Integral actuatorWork, loadWork, dampingLoss;
    double Wact = 0, Wload = 0, Ddamp = 0;
    double E0 = 0, E = 0, maxKE = 0, maxStrain = 0;
    double maxW = 0, tMaxW = 0, lastW = 0;
    std::vector<double> lastAngles;
    int nextProgress = 1;
    std::vector<std::string> columns;
    std::string rowsText;
    int rows = 0;

    void reset() {
        samples = 0;
        lastT = -1;
        Wact = Wload = Ddamp = 0;
        actuatorWork = loadWork = dampingLoss = Integral();
        maxKE = maxStrain = maxW = tMaxW = lastW = 0;
        nextProgress = 1;
        rowsText.clear();
        rows = 0;
    }

    void checkInterrupt(double t) const {
        if (interrupt && *interrupt)
            throw RunStopped(*interrupt == SIGINT    ? "interrupted by SIGINT"
                             : *interrupt == SIGTERM ? "interrupted by SIGTERM"
                                                     : "interrupted by a signal",
                             t);
    }

    void sample(const State& s, bool forceRow) {
        const double t = s.getTime();
        checkInterrupt(t);
        const Vector& q = s.getQ();
        const Vector& u = s.getU();
        for (int i = 0; i < q.size(); ++i)
            if (!std::isfinite(q[i]))
                throw RunStopped(
                    "non-finite state (generalized coordinate " + std::to_string(i) + ")", t);
        for (int i = 0; i < u.size(); ++i)
            if (!std::isfinite(u[i]))
                throw RunStopped("non-finite state (generalized speed " + std::to_string(i) + ")",
                                 t);
        system->realize(s, Stage::Acceleration);
        const FlexiblePlate& plate = wing->getOuterPlate();
        const Vector eta = plate.getModalAmplitudes(s);
        const Vector etad = plate.getModalRates(s);
        const double Pact = wing->calcActuatorPower(s);
        double Pload = 0;
        if (spec->hasModalLoad && spec->modalLoadMode < etad.size())
            Pload += spec->modalLoad(t) * etad[spec->modalLoadMode];
        if (spec->hasPointLoad) {
            const Vec3 dirUnit = spec->pointLoadDirection / spec->pointLoadDirection.norm();
            const Vec3 dir_G =
                spec->pointLoadInGround ? dirUnit : plate.getFrame().getBodyRotation(s) * dirUnit;
            const Vec3 v = plate.findPointVelocityInGround(s, spec->pointLoadPoint_m[0],
                                                           spec->pointLoadPoint_m[1]);
            Pload += spec->pointLoad(t) * (~dir_G * v);
        }
        double D = 0;
        for (int i = 0; i < etad.size(); ++i)
            D += 2 * spec->dampingRatio * omega[size_t(i)] * etad[i] * etad[i];
        if (lastT < 0) {
            actuatorWork.start(t, Pact);
            loadWork.start(t, Pload);
            dampingLoss.start(t, D);
        } else if (t > lastT) {
            actuatorWork.add(t, Pact);
            loadWork.add(t, Pload);
            dampingLoss.add(t, D);
        }
        Wact = actuatorWork.value;
        Wload = loadWork.value;
        Ddamp = dampingLoss.value;
        lastT = t;
        const double KE = system->calcKineticEnergy(s);
        const double strain = plate.calcStrainEnergy(s);
        E = system->calcEnergy(s);
        if (samples == 0) E0 = E;
        maxKE = std::max(maxKE, KE);
        maxStrain = std::max(maxStrain, strain);
        const double w = wing->calcTipDeflection(s);
        if (!std::isfinite(w) || !std::isfinite(E))
            throw RunStopped("non-finite tip deflection or energy", t);
        const double constraintError = plate.calcConstraintError(s);
        if (!std::isfinite(constraintError)) throw RunStopped("non-finite constraint error", t);
        if (maxConstraintError > 0 && constraintError > maxConstraintError)
            throw RunStopped(
                "the plate's foreshortening constraint cannot be satisfied: its error " +
                    num(constraintError) + " m exceeds " + num(maxConstraintError) + " m (" +
                    num(spec->maxConstraintErrorFactor) + " x the constraint tolerance x the span)",
                t);
        if (spec->maxEnergyGrowth > 0 && samples >= 16 && samples % 2 == 0) {
            // Energy created by the integration (the balance's residual), against
            // the energy that moved; a floor keeps round-off of E0 from counting.
            // Checked on completed Simpson pairs only, and not in the first 16
            // samples, where the work integrals are not yet accurate.
            const double created = E - E0 - Wact - Wload + Ddamp;
            const double scale =
                std::max({std::abs(Wact) + std::abs(Wload), Ddamp, maxKE + maxStrain});
            if (created > spec->maxEnergyGrowth * scale && created > 1e-9 * (1 + std::abs(E0)))
                throw RunStopped(
                    "energy growing without bound: the energy balance E - E0 - W + D = " +
                        num(created) + " J exceeds max_energy_growth = " +
                        num(spec->maxEnergyGrowth) + " of the energy scale " + num(scale) +
                        " J (energy created by the integration; try a smaller accuracy or "
                        "max_step_s)",
                    t);
        }
        lastW = w;
        if (std::abs(w) > maxW) {
            maxW = std::abs(w);
            tMaxW = t;
        }
        const int nh = wing->getNumHinges();
        lastAngles.assign(size_t(nh), 0.0);
        for (int k = 0; k < nh; ++k) lastAngles[size_t(k)] = wing->getHingeAngle(s, k) / kDeg;

        if (spec->writeCsv && (forceRow || samples % rowEvery == 0)) {
            const Vec3 tip = wing->findTipLocationInGround(s);
            std::vector<double> row;
            row.push_back(t);
            for (int k = 0; k < nh; ++k) row.push_back(wing->getHingeAngle(s, k) / kDeg);
            for (int k = 0; k < nh; ++k) row.push_back(wing->getHingeRate(s, k) / kDeg);
            for (int k = 0; k < nh; ++k) row.push_back(wing->calcHingeTorque(s, k));
            row.push_back(w);
            row.push_back(tip[0]);
            row.push_back(tip[1]);
            row.push_back(tip[2]);
            for (int i = 0; i < spec->numModes; ++i) row.push_back(i < eta.size() ? eta[i] : 0.0);
            row.push_back(strain);
            row.push_back(KE);
            row.push_back(E);
            row.push_back(Wact);
            row.push_back(Wload);
            row.push_back(Ddamp);
            row.push_back(E - E0 - Wact - Wload + Ddamp);
            row.push_back(constraintError);
            for (size_t i = 0; i < row.size(); ++i)
                if (!std::isfinite(row[i]))
                    throw RunStopped("non-finite value in CSV column " +
                                         (i < columns.size() ? columns[i] : std::to_string(i)),
                                     t);
            char b[32];
            for (size_t i = 0; i < row.size(); ++i) {
                std::snprintf(b, sizeof b, "%.10g", row[i]);
                rowsText += b;
                rowsText += i + 1 < row.size() ? ',' : '\n';
            }
            ++rows;
        }
        ++samples;
        if (progress) {
            const double T = spec->duration_s;
            while (nextProgress <= 20 && t >= T * nextProgress / 20.0 * (1 - 1e-12)) {
                const double wall =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart)
                        .count();
                char b[160];
                std::snprintf(b, sizeof b,
                              "flexfold run: %3d%%  t = %.3f s of %.3f s  (wall %.1f s)\n",
                              5 * nextProgress, t, T, wall);
                *progress << b << std::flush;
                ++nextProgress;
            }
        }
    }
};

class RunRecorder : public PeriodicEventReporter {
public:
    RunRecorder(std::shared_ptr<RunData> data, double interval)
        : PeriodicEventReporter(interval), d_(std::move(data)) {}
    void handleEvent(const State& s) const override { d_->sample(s, false); }

private:
    std::shared_ptr<RunData> d_;
};

}  // namespace

struct ScenarioRun::Impl {
    ScenarioSpec spec;
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::unique_ptr<FoldingWing> wing;
    std::shared_ptr<RunData> data = std::make_shared<RunData>();
    bool realized = false;
    State initial;
};

ScenarioRun::ScenarioRun(const ScenarioSpec& spec) : impl_(std::make_unique<Impl>()) {
    Impl& d = *impl_;
    d.spec = spec;
    d.matter.setShowDefaultGeometry(false);
    const std::string where = spec.fileName.empty() ? std::string("scenario") : spec.fileName;
    try {
        FoldingWingGeometry geometry = spec.wing.makeGeometry();
        FoldingWingOptions o;
        o.plate.fidelity = spec.fidelity;
        o.plate.numModes = spec.numModes;
        if (spec.dampingRatio > 0) o.plate.dampingRatio = {spec.dampingRatio};
        for (const ScenarioHinge& h : spec.hinges) {
            HingeActuation a = h.actuation;
            a.torque = h.torque.toFunction();
            o.hinges.push_back(a);
        }
        d.wing = std::make_unique<FoldingWing>(d.forces, d.matter.updGround(),
                                               scenarioWingPlacement(), geometry, o);
        FlexiblePlate& plate = d.wing->updOuterPlate();
        if (spec.hasModalLoad && !spec.modalLoad.isNone())
            plate.addModalForce(spec.modalLoadMode, spec.modalLoad.toFunction());
        if (spec.hasPointLoad && !spec.pointLoad.isNone())
            plate.addPointForce(spec.pointLoadPoint_m[0], spec.pointLoadPoint_m[1],
                                spec.pointLoadDirection, spec.pointLoadInGround,
                                spec.pointLoad.toFunction());
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
    }
    if (spec.gravity) Force::UniformGravity(d.forces, d.matter, spec.gravity_m_s2);

    // Power and energy are sampled more finely than the CSV rows (at least 16
    // samples per period of the first retained mode), from interpolated states.
    RunData& r = *d.data;
    r.spec = &d.spec;
    r.system = &d.system;
    r.wing = d.wing.get();
    const PlateModel& pm = d.wing->getOuterPlate().getPlateModel();
    for (int i = 0; i < spec.numModes; ++i) r.omega.push_back(pm.getNaturalFrequency_rad_s(i));
    const double T1 = 2 * Pi / pm.getNaturalFrequency_rad_s(0);
    r.rowEvery = std::max(1, int(std::ceil(spec.reportInterval_s / (T1 / 16) - 1e-9)));
    r.rowEvery =
        std::min(r.rowEvery + r.rowEvery % 2, 64);  // even: rows fall on completed Simpson pairs
    r.sampleInterval = spec.reportInterval_s / r.rowEvery;
    const double ctol = spec.constraintTolerance > 0 ? spec.constraintTolerance : spec.accuracy;
    r.maxConstraintError =
        spec.maxConstraintErrorFactor * ctol * spec.wing.outerPlate.planform.span_m;
    d.system.addEventReporter(new RunRecorder(d.data, r.sampleInterval));
}

ScenarioRun::~ScenarioRun() = default;

const ScenarioSpec& ScenarioRun::getSpec() const {
    return impl_->spec;
}
MultibodySystem& ScenarioRun::updSystem() {
    return impl_->system;
}
const MultibodySystem& ScenarioRun::getSystem() const {
    return impl_->system;
}
const SimbodyMatterSubsystem& ScenarioRun::getMatter() const {
    return impl_->matter;
}
const FoldingWing& ScenarioRun::getWing() const {
    return *impl_->wing;
}

const State& ScenarioRun::getInitialState() {
    Impl& d = *impl_;
    if (d.realized) return d.initial;
    State s = d.system.realizeTopology();
    d.system.realize(s, Stage::Model);
    d.wing->setInitialState(s);
    if (d.spec.initialDeflection == "static" && d.spec.gravity &&
        d.spec.fidelity != Fidelity::Rigid) {
        // η = K⁻¹ Q with Q_i = (g·z_F) ∫ m φ_i dA: the linear static deflection
        // under the gravity component normal to the plate in its initial pose.
        d.system.realize(s, Stage::Position);
        const FlexiblePlate& plate = d.wing->getOuterPlate();
        const Vec3 g_F = ~plate.getFrame().getBodyRotation(s) * d.spec.gravity_m_s2;
        const ModalData md = plate.getPlateModel().calcModalData(d.spec.numModes);
        Vector eta(d.spec.numModes, 0.0);
        for (int i = 0; i < d.spec.numModes; ++i) eta[i] = g_F[2] * md.a[i] / md.K(i, i);
        plate.setModalAmplitudes(s, eta);
    }
    d.system.realize(s, Stage::Velocity);
    d.initial = s;
    d.realized = true;
    return d.initial;
}

ScenarioResult ScenarioRun::run(const ScenarioRunOptions& options) {
    Impl& d = *impl_;
    const ScenarioSpec& sp = d.spec;
    const State& s0 = getInitialState();
    RunData& r = *d.data;
    r.reset();
    r.progress = options.progress;
    r.interrupt = options.interrupt;
    r.wallStart = std::chrono::steady_clock::now();

    std::unique_ptr<Integrator> integ;
    if (sp.integrator == "rk-merson")
        integ = std::make_unique<RungeKuttaMersonIntegrator>(d.system);
    else if (sp.integrator == "rk3")
        integ = std::make_unique<RungeKutta3Integrator>(d.system);
    else if (sp.integrator == "rk-feldberg")
        integ = std::make_unique<RungeKuttaFeldbergIntegrator>(d.system);
    else if (sp.integrator == "cpodes")
        integ = std::make_unique<CPodesIntegrator>(d.system, CPodes::BDF, CPodes::Newton);
    else if (sp.integrator == "verlet")
        integ = std::make_unique<VerletIntegrator>(d.system);
    else
        throw std::invalid_argument("unknown integrator '" + sp.integrator + "'");
    integ->setAccuracy(sp.accuracy);
    integ->setConstraintTolerance(sp.constraintTolerance > 0 ? sp.constraintTolerance
                                                             : sp.accuracy);
    if (sp.maxStep_s > 0) integ->setMaximumStepSize(sp.maxStep_s);

    ScenarioResult res;
    const int nh = d.wing->getNumHinges();
    r.columns.clear();
    r.columns.push_back("t_s");
    for (int k = 0; k < nh; ++k) r.columns.push_back("theta" + std::to_string(k + 1) + "_deg");
    for (int k = 0; k < nh; ++k)
        r.columns.push_back("theta" + std::to_string(k + 1) + "_dot_deg_s");
    for (int k = 0; k < nh; ++k) r.columns.push_back("tau" + std::to_string(k + 1) + "_N_m");
    for (const char* c : {"w_tip_m", "tip_x_m", "tip_y_m", "tip_z_m"}) r.columns.push_back(c);
    for (int i = 0; i < sp.numModes; ++i) r.columns.push_back("eta" + std::to_string(i + 1));
    for (const char* c :
         {"strain_energy_J", "kinetic_energy_J", "total_energy_J", "actuator_work_J", "load_work_J",
          "damping_loss_J", "energy_residual_J", "constraint_error_m"})
        r.columns.push_back(c);

    double tFail = 0;
    // Simbody asserts (its Debian build keeps assertions) when an integrator
    // that never initialised is asked for its time or step count.
    bool initialized = false;
    try {
        TimeStepper ts(d.system, *integ);
        try {
            ts.initialize(s0);
            initialized = true;
        } catch (const std::exception& e) {
            throw RunStopped(
                std::string("the initial state cannot be assembled (constraints that cannot be "
                            "satisfied?): ") +
                    e.what(),
                s0.getTime());
        }
        // Return every few hundred internal steps (and at every report) so
        // that an interrupt is seen even when the step size has collapsed and
        // no report comes.
        integ->setInternalStepLimit(200);
        ts.setReportAllSignificantStates(true);
        while (integ->getTime() < sp.duration_s * (1 - 1e-12) && !integ->isSimulationOver()) {
            ts.stepTo(sp.duration_s);
            if (r.interrupt && *r.interrupt) r.checkInterrupt(integ->getTime());
        }
        if (integ->getTime() < sp.duration_s * (1 - 1e-12)) {
            // The integrator ends a run early only on termination requests.
            const std::string why =
                integ->isSimulationOver()
                    ? Integrator::getTerminationReasonString(integ->getTerminationReason())
                    : std::string("unknown reason");
            throw RunStopped("the integrator stopped early (" + why + ")", integ->getTime());
        }
        if (r.lastT < sp.duration_s * (1 - 1e-12)) r.sample(integ->getState(), true);
        res.complete = true;
    } catch (const RunStopped& e) {
        res.failure = e.what();
        tFail = e.t;
    } catch (const std::exception& e) {
        res.failure = std::string("integration failed: ") + e.what();
        tFail = initialized ? integ->getTime() : s0.getTime();
    }
    // Trim Simbody's multi-line messages to their first meaningful lines.
    if (res.failure.size() > 600) res.failure = res.failure.substr(0, 600) + "...";
    for (char& c : res.failure)
        if (c == '\n' || c == '\r') c = ' ';

    res.wallTime_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - r.wallStart).count();
    res.steps = initialized ? integ->getNumStepsTaken() : 0;
    res.rows = r.rows;
    res.endTime_s = std::max(r.lastT, 0.0);
    res.maxAbsTipDeflection_m = r.maxW;
    res.timeOfMaxTipDeflection_s = r.tMaxW;
    res.finalTipDeflection_m = r.lastW;
    res.finalAngles_deg = r.lastAngles;
    res.initialEnergy_J = r.E0;
    res.finalEnergy_J = r.E;
    res.actuatorWork_J = r.Wact;
    res.loadWork_J = r.Wload;
    res.dampingLoss_J = r.Ddamp;
    res.energyResidual_J = r.E - r.E0 - r.Wact - r.Wload + r.Ddamp;
    res.energyScale_J =
        std::max({std::abs(r.Wact) + std::abs(r.Wload), r.Ddamp, r.maxKE + r.maxStrain});

    if (!options.outDir.empty()) {
        std::filesystem::create_directories(options.outDir);
        if (sp.writeCsv) {
            std::string text;
            if (!res.complete) {
                char b[64];
                std::snprintf(b, sizeof b, " at t = %.6g s", tFail);
                text += "# partial: " + res.failure + b + "\n";
            }
            text += "# flexfold run " + sp.fileName + ": fidelity " + toString(sp.fidelity) + ", " +
                    std::to_string(sp.numModes) +
                    " modes; angles in degrees, w_tip along the outer plate's z_F\n";
            for (size_t i = 0; i < r.columns.size(); ++i)
                text += r.columns[i] + (i + 1 < r.columns.size() ? "," : "\n");
            text += r.rowsText;
            writeFileAtomically(options.outDir + "/timeseries.csv", text);
        }
        writeFileAtomically(options.outDir + "/summary.json", res.toJson(sp));
    }
    return res;
}

}  // namespace flexfold
