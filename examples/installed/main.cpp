// Builds a folding-wing outer plate on a hinge from the installed package and
// prints its first frequency, both from the plate model and from the Simbody
// system (linearised), which must agree.
#include <flexfold/element/FlexiblePlate.h>
#include <flexfold/element/Linearization.h>
#include <flexfold/element/PlateModel.h>

#include <cstdio>
#include <exception>

int main() {
#ifdef NDEBUG
    // flexfold's package keeps NDEBUG out of its consumers (Debian's Simbody
    // 3.7 changes class layouts under NDEBUG and crashes).
    std::fprintf(stderr, "error: compiled with NDEBUG defined\n");
    return 1;
#endif
    try {
        flexfold::Planform planform = flexfold::Planform::rectangle(0.2, 0.4);
        flexfold::Material material;  // 2 mm, 1600 kg/m^3, 10 GPa, nu 0.3
        auto model = std::make_shared<flexfold::PlateModel>(planform, material);

        SimTK::MultibodySystem system;
        SimTK::SimbodyMatterSubsystem matter(system);
        SimTK::GeneralForceSubsystem forces(system);
        SimTK::MobilizedBody::Weld root(
            matter.Ground(),
            SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1))));
        flexfold::FlexiblePlate plate(forces, root, model);
        SimTK::State state = system.realizeTopology();
        system.realize(state, SimTK::Stage::Velocity);
        const auto lin = flexfold::linearize(system, state, {&plate});
        std::printf("first frequency: plate model %.6f Hz, Simbody system %.6f Hz\n",
                    model->getNaturalFrequency_Hz(0), lin.frequencies_Hz.at(0));
        const double rel = lin.frequencies_Hz.at(0) / model->getNaturalFrequency_Hz(0) - 1;
        return (rel < 1e-6 && rel > -1e-6) ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
