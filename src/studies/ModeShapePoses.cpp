// The mode shapes of a frequencies case posed for drawing
// (flexfold/studies/ModeShapePoses.h).
#include "flexfold/studies/ModeShapePoses.h"
#include "studies/internal/Study.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace flexfold {

ModeShapePoses::ModeShapePoses(const StudySpec& spec, const StudyCase& c,
                               const std::string& outDir) {
    if (spec.getKind() != StudyKind::Frequencies)
        throw std::invalid_argument(spec.fileName + ": study = \"" + toString(spec.getKind()) +
                                    "\" has no mode shapes (only study = \"frequencies\")");
    const std::string path = outDir + "/cases/" + c.id + "/case.json";
    if (!std::filesystem::is_regular_file(path))
        throw std::invalid_argument(path + ": no such case file (run the study first)");
    const std::string text = internal::readTextFile(path);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
        const nlohmann::json& shapes = j.at("mode_shapes");
        for (size_t k = 0; k < shapes.size(); ++k) {
            Mode m;
            m.eta = shapes[k].at("eta").get<std::vector<double>>();
            m.hinge_rad = shapes[k].at("hinge_rad").get<std::vector<double>>();
            m.frequency_Hz = j.at("frequencies_Hz").at(k).get<double>();
            m.lambda = j.at("lambda").at(k).get<double>();
            modes_.push_back(std::move(m));
        }
    } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(path + ": not a frequencies case file (" + e.what() + ")");
    }
    fidelity_ = c.fidelity;
    reach_m_ = spec.base.wing.outerPlate.planform.span_m;
    for (const RigidPanel& p : spec.base.wing.innerPanels) reach_m_ += p.planform.span_m;
    run_ = std::make_unique<ScenarioRun>(c.scenario);
    equilibrium_ = run_->getInitialState();
}

ModeShapePoses::~ModeShapePoses() = default;

int ModeShapePoses::getNumModes() const {
    return int(modes_.size());
}

const ModeShapePoses::Mode& ModeShapePoses::getMode(int k) const {
    if (k < 0 || k >= getNumModes())
        throw std::invalid_argument("ModeShapePoses: mode " + std::to_string(k) +
                                    " is out of range; allowed: 0.." +
                                    std::to_string(getNumModes() - 1));
    return modes_[size_t(k)];
}

double ModeShapePoses::getFrequency_Hz(int k) const {
    return getMode(k).frequency_Hz;
}

double ModeShapePoses::getLambda(int k) const {
    return getMode(k).lambda;
}

const SimTK::MultibodySystem& ModeShapePoses::getSystem() const {
    return run_->getSystem();
}

const FoldingWing& ModeShapePoses::getWing() const {
    return run_->getWing();
}

SimTK::State ModeShapePoses::calcPosedState(int k) const {
    const Mode& m = getMode(k);
    const FlexiblePlate& plate = getWing().getOuterPlate();
    const PlateModel& pm = plate.getPlateModel();
    const SimTK::SimbodyMatterSubsystem& matter = run_->getMatter();
    const std::vector<RigidCoordinate> hinges = getWing().getHingeCoordinates();
    // Largest deflection of the plate part (grid) and of the hinge part.
    const double wmax = internal::calcLargestDeflection(pm, m.eta, int(m.eta.size()));
    double hmax = 0;
    for (double h : m.hinge_rad) hmax = std::max(hmax, std::abs(h) * reach_m_);
    const double scale = 0.12 * pm.getPlanform().span_m / std::max(1e-300, std::max(wmax, hmax));

    SimTK::State s = equilibrium_;
    SimTK::Vector eta(fidelity_ != Fidelity::Rigid ? plate.getNumModes() : 0, 0.0);
    for (size_t i = 0; i < m.eta.size() && int(i) < eta.size(); ++i) eta[int(i)] = scale * m.eta[i];
    if (fidelity_ != Fidelity::Rigid) plate.setModalAmplitudes(s, eta);
    for (size_t i = 0; i < hinges.size() && i < m.hinge_rad.size(); ++i) {
        const SimTK::MobilizedBody& body = matter.getMobilizedBody(hinges[i].body);
        const double q0 = body.getOneQ(equilibrium_, hinges[i].which);
        body.setOneQ(s, hinges[i].which, q0 + scale * m.hinge_rad[i]);
    }
    // Again: the carriers follow the new hinge pose.
    if (fidelity_ != Fidelity::Rigid) plate.setModalAmplitudes(s, eta);
    getSystem().realize(s, SimTK::Stage::Position);
    return s;
}

}  // namespace flexfold
