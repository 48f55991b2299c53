// Simbody's own viewer shows the plate: a SimTK::Visualizer (which starts
// Debian's simbody-visualizer) on a private Xvfb display, a screenshot of
// the display with xwd, and a count of the plate's colour on screen, before
// and after PlateDecorationGenerator is added.
#include "flexfold/element/PlateDecorations.h"
#include "support/ScratchDir.h"
#include "support/TestSupport.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace SimTK;

bool onPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::string p = path ? path : "";
    size_t start = 0;
    while (start <= p.size()) {
        const size_t end = p.find(':', start);
        const std::string dir = p.substr(start, end == std::string::npos ? end : end - start);
        if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return false;
}

// An Xvfb server on a free display (-displayfd), stopped by its pid.
struct Xvfb {
    pid_t pid = -1;
    std::string display;
    Xvfb() {
        int fds[2];
        if (::pipe(fds) != 0) return;
        pid = ::fork();
        if (pid == 0) {
            ::close(fds[0]);
            const int devnull = ::open("/dev/null", O_WRONLY);
            ::dup2(devnull, 1);
            ::dup2(devnull, 2);
            const std::string fd = std::to_string(fds[1]);
            ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "800x600x24",
                     "-nolisten", "tcp", (char*)nullptr);
            ::_exit(127);
        }
        ::close(fds[1]);
        char buf[32] = {0};
        ssize_t n = 0, got = 0;
        while (got < 31 && (n = ::read(fds[0], buf + got, size_t(31 - got))) > 0) {
            got += n;
            if (buf[got - 1] == '\n') break;
        }
        ::close(fds[0]);
        if (got > 0) display = ":" + std::string(buf, size_t(got - (buf[got - 1] == '\n')));
    }
    ~Xvfb() {
        if (pid > 0) {
            ::kill(pid, SIGTERM);
            ::waitpid(pid, nullptr, 0);
        }
    }
};

// The X display's root window, decoded from xwd's output (XWD format:
// big-endian header, then the colormap, then the pixels).
struct Screenshot {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
    bool take(const std::string& display, const std::string& file) {
        const std::string cmd = "xwd -root -silent -display " + display + " -out '" + file + "'";
        if (std::system(cmd.c_str()) != 0) return false;
        std::ifstream in(file, std::ios::binary);
        std::vector<unsigned char> d((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
        if (d.size() < 100) return false;
        auto u32 = [&](size_t i) {
            return uint32_t(d[4 * i]) << 24 | uint32_t(d[4 * i + 1]) << 16 |
                   uint32_t(d[4 * i + 2]) << 8 | uint32_t(d[4 * i + 3]);
        };
        const uint32_t headerSize = u32(0), byteOrder = u32(7), bitsPerPixel = u32(11),
                       bytesPerLine = u32(12), redMask = u32(14), greenMask = u32(15),
                       blueMask = u32(16), ncolors = u32(19);
        width = int(u32(4));
        height = int(u32(5));
        const size_t bpp = bitsPerPixel / 8, start = headerSize + size_t(ncolors) * 12;
        if (bpp < 3 || bpp > 4 || d.size() < start + size_t(height) * bytesPerLine) return false;
        auto channel = [](uint32_t v, uint32_t mask) {
            int shift = 0;
            while (mask && !(mask & 1)) {
                mask >>= 1;
                ++shift;
            }
            return (unsigned char)(((v >> shift) & mask) * 255 / (mask ? mask : 1));
        };
        rgb.resize(size_t(width) * height * 3);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const unsigned char* p = &d[start + size_t(y) * bytesPerLine + size_t(x) * bpp];
                uint32_t v = 0;
                for (size_t b = 0; b < bpp; ++b)
                    v |= byteOrder == 0 ? uint32_t(p[b]) << (8 * b)
                                        : uint32_t(p[b]) << (8 * (bpp - 1 - b));
                unsigned char* o = &rgb[(size_t(y) * width + x) * 3];
                o[0] = channel(v, redMask);
                o[1] = channel(v, greenMask);
                o[2] = channel(v, blueMask);
            }
        return true;
    }
    // Pixels of the plate's orange (1, 0.5, 0) under any shading: red
    // dominant, green about half of it, little blue.
    int countOrange() const {
        int n = 0;
        for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
            const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
            if (r >= 40 && g >= 0.3 * r && g <= 0.7 * r && b <= 0.25 * r) ++n;
        }
        return n;
    }
    void writePpm(const std::string& path) const {
        std::ofstream out(path, std::ios::binary);
        out << "P6 " << width << " " << height << " 255\n";
        out.write(reinterpret_cast<const char*>(rgb.data()), std::streamsize(rgb.size()));
    }
};

}  // namespace

TEST(SimbodyVisualizer, ShowsThePlateDrawnByTheDecorationGenerator) {
    FLEXFOLD_REQUIRE_TOOL(onPath("Xvfb") && onPath("xwd"),
                          "Xvfb and xwd are needed (apt-get install xvfb x11-apps)");
    Xvfb x;
    ASSERT_FALSE(x.display.empty()) << "Xvfb did not start";
    ::setenv("DISPLAY", x.display.c_str(), 1);
    // Debian's Simbody is built without NDEBUG, so its Visualizer looks for
    // "simbody-visualizer_d"; the package ships "simbody-visualizer".
    ::setenv("SIMBODY_VISUALIZER_NAME", "simbody-visualizer", 0);

    flexfold::Planform pf = flexfold::Planform::rectangle(0.3, 0.2);
    flexfold::PlateModelOptions opt;
    opt.spanwiseFunctions = 4;
    opt.chordwiseFunctions = 3;
    auto model = std::make_shared<flexfold::PlateModel>(pf, flexfold::Material(), opt);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    flexfold::FlexiblePlateOptions po;
    po.fidelity = flexfold::Fidelity::Nonlinear;
    po.numModes = 4;
    flexfold::FlexiblePlate plate(forces, base, model, po);

    Visualizer viz(system);
    viz.setShutdownWhenDestructed(true);
    viz.setBackgroundType(Visualizer::SolidColor);
    viz.setBackgroundColor(White);

    State s = system.realizeTopology();
    system.realize(s, Stage::Model);
    Vector eta(4, 0.0);
    eta[0] = 0.05 * std::sqrt(model->getMass_kg()) * pf.span_m;
    plate.setModalAmplitudes(s, eta);
    system.realize(s, Stage::Position);

    // The screenshots go to a folder of this process, removed at the end.
    const flexfold::test::ScratchDir scratch("flexfold-visualizer-test-");
    const std::string file = scratch.getPath() + "/visualizer.xwd";
    Screenshot shot;
    // Without the generator Simbody draws only its default frames and points.
    viz.report(s);
    viz.zoomCameraToShowAllGeometry();
    viz.report(s);
    std::this_thread::sleep_for(std::chrono::seconds(3));
    ASSERT_TRUE(shot.take(x.display, file)) << "xwd failed";
    const int before = shot.countOrange();
    EXPECT_LT(before, 50) << "orange on screen before the plate was added";

    viz.addDecorationGenerator(new flexfold::PlateDecorationGenerator(plate));
    int after = 0;
    for (int attempt = 0; attempt < 20 && after < 1000; ++attempt) {
        viz.report(s);
        viz.zoomCameraToShowAllGeometry();  // the plate is now the largest thing drawn
        viz.report(s);
        std::this_thread::sleep_for(std::chrono::seconds(1));
        ASSERT_TRUE(shot.take(x.display, file)) << "xwd failed";
        after = shot.countOrange();
    }
    // The last screenshot is kept for a person to look at, in test-renders/
    // of the test's working folder (as the renderer's tests keep theirs).
    std::filesystem::create_directories("test-renders");
    const std::string ppm = "test-renders/simbody-visualizer.ppm";
    shot.writePpm(ppm);
    std::printf("simbody-visualizer on %s: %d plate-coloured pixels of %d x %d (before: %d); %s\n",
                x.display.c_str(), after, shot.width, shot.height, before, ppm.c_str());
    // Zoomed to fit (with the base body's frame) the plate covers a few thousand pixels.
    EXPECT_GT(after, 1000);
}
