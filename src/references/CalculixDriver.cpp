#include "flexfold/references/CalculixDriver.h"
#include "flexfold/util/ChildProcess.h"
#include "util/Require.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace flexfold {
namespace {

constexpr double kPi = 3.14159265358979323846;

using internal::formatNumber;

[[noreturn]] void bad(const std::string& what) {
    throw std::invalid_argument("CalculixDriver: " + what);
}

// ---------------------------------------------------------------- geometry --
// The driver computes the planform geometry from its public fields itself
// (y_LE = x tan Λ_LE, y_TE = c_root + x tan Λ_TE), so it does not depend on
// the plate model's implementation.
struct Geometry {
    double a, c0, tanLE, tanTE;
    double yLE(double x) const { return x * tanLE; }
    double yTE(double x) const { return c0 + x * tanTE; }
    double chord(double x) const { return yTE(x) - yLE(x); }
    void map(double s, double t, double& x, double& y) const {
        x = s * a;
        y = yLE(x) + t * chord(x);
    }
    void unmap(double x, double y, double& s, double& t) const {
        s = x / a;
        t = (y - yLE(x)) / chord(x);
    }
};

Geometry checkedGeometry(const Planform& p) {
    const auto finite = [](double v) { return std::isfinite(v); };
    if (!finite(p.rootChord_m) || p.rootChord_m <= 0)
        bad("root chord " + formatNumber(p.rootChord_m) + " m must be > 0");
    if (!finite(p.span_m) || p.span_m <= 0)
        bad("span " + formatNumber(p.span_m) + " m must be > 0");
    const double lim = 0.5 * kPi;
    if (!finite(p.leadingEdgeSweep_rad) || std::abs(p.leadingEdgeSweep_rad) >= lim)
        bad("leading-edge sweep " + formatNumber(p.leadingEdgeSweep_rad) +
            " rad must be in (-pi/2, pi/2)");
    if (!finite(p.trailingEdgeSweep_rad) || std::abs(p.trailingEdgeSweep_rad) >= lim)
        bad("trailing-edge sweep " + formatNumber(p.trailingEdgeSweep_rad) +
            " rad must be in (-pi/2, pi/2)");
    Geometry g{p.span_m, p.rootChord_m, std::tan(p.leadingEdgeSweep_rad),
               std::tan(p.trailingEdgeSweep_rad)};
    if (!(g.chord(g.a) > 0))
        bad("tip chord " + formatNumber(g.chord(g.a)) + " m must be > 0 (the edges cross)");
    return g;
}

void checkMaterial(const Material& m) {
    const auto finite = [](double v) { return std::isfinite(v); };
    if (!finite(m.youngsModulus_Pa) || m.youngsModulus_Pa <= 0)
        bad("Young's modulus " + formatNumber(m.youngsModulus_Pa) + " Pa must be > 0");
    if (!finite(m.poissonRatio) || m.poissonRatio <= -1 || m.poissonRatio >= 0.5)
        bad("Poisson's ratio " + formatNumber(m.poissonRatio) + " must be in (-1, 0.5)");
    if (!finite(m.density_kg_m3) || m.density_kg_m3 <= 0)
        bad("density " + formatNumber(m.density_kg_m3) + " kg/m^3 must be > 0");
    if (!finite(m.thickness_m) || m.thickness_m <= 0)
        bad("thickness " + formatNumber(m.thickness_m) + " m must be > 0");
}

void checkModes(int numModes) {
    if (numModes < 1 || numModes > 200)
        bad("number of modes " + std::to_string(numModes) + " must be in [1, 200]");
}

// Serendipity (8-node) or bilinear (4-node) shape functions at (xi, eta) in
// [-1, 1]^2, in ccx's node order: corners counter-clockwise from (-1,-1),
// then the mid-side nodes of edges 1-2, 2-3, 3-4, 4-1.
void shapeFunctions(bool quadratic, double xi, double eta, double* N) {
    static const double cx[4] = {-1, 1, 1, -1}, cy[4] = {-1, -1, 1, 1};
    if (!quadratic) {
        for (int k = 0; k < 4; ++k) N[k] = 0.25 * (1 + cx[k] * xi) * (1 + cy[k] * eta);
        return;
    }
    for (int k = 0; k < 4; ++k)
        N[k] = 0.25 * (1 + cx[k] * xi) * (1 + cy[k] * eta) * (cx[k] * xi + cy[k] * eta - 1);
    N[4] = 0.5 * (1 - xi * xi) * (1 - eta);
    N[5] = 0.5 * (1 + xi) * (1 - eta * eta);
    N[6] = 0.5 * (1 - xi * xi) * (1 + eta);
    N[7] = 0.5 * (1 - xi) * (1 - eta * eta);
}

// Element boundaries in the mapped coordinate u in [0, 1]:
// u_k = (1 − g) k/n + g G(k/n), with G refining towards the root only
// (spanwise, G = 1 − cos(π u/2)) or towards both edges (chordwise,
// G = (1 − cos(π u))/2). g = 0 is the uniform mesh.
std::vector<double> breakpoints(int n, double g, bool bothEnds) {
    std::vector<double> u(n + 1);
    for (int k = 0; k <= n; ++k) {
        const double v = double(k) / n;
        const double G = bothEnds ? 0.5 * (1 - std::cos(kPi * v)) : 1 - std::cos(0.5 * kPi * v);
        u[k] = (1 - g) * v + g * G;
    }
    u.front() = 0;
    u.back() = 1;
    return u;
}

// Element index and local coordinate of u in the breakpoints.
void findInterval(const std::vector<double>& u, double v, int& i, double& xi) {
    const int n = int(u.size()) - 1;
    i = int(std::upper_bound(u.begin(), u.end(), v) - u.begin()) - 1;
    i = std::clamp(i, 0, n - 1);
    xi = 2 * (v - u[i]) / (u[i + 1] - u[i]) - 1;
}

// Element containing the plate point and its local coordinates.
struct Location {
    int element;
    double xi, eta;
};

Location locate(const Geometry& g, const FeMeshOptions& o, double x, double y, const char* what) {
    const double tol = 1e-9 * std::max(g.a, g.c0);
    if (!std::isfinite(x) || !std::isfinite(y) || x < -tol || x > g.a + tol ||
        y < g.yLE(std::clamp(x, 0.0, g.a)) - tol || y > g.yTE(std::clamp(x, 0.0, g.a)) + tol)
        bad(std::string(what) + " (" + formatNumber(x) + ", " + formatNumber(y) +
            ") m lies outside the planform (x in [0, " + formatNumber(g.a) +
            "], y between the leading and trailing edges)");
    double s, t;
    g.unmap(std::clamp(x, 0.0, g.a), y, s, t);
    s = std::clamp(s, 0.0, 1.0);
    t = std::clamp(t, 0.0, 1.0);
    const int ny = o.chordwiseElements;
    int i, j;
    double xi, eta;
    findInterval(breakpoints(o.spanwiseElements, o.spanwiseGrading, false), s, i, xi);
    findInterval(breakpoints(ny, o.chordwiseGrading, true), t, j, eta);
    return {i * ny + j, xi, eta};
}

// ------------------------------------------------------------------ deck ---
struct DeckSpec {
    CalculixDriver::DeckKind kind;
    int numModes = 1;
    SpinAxis axis = SpinAxis::HingeLine;
    double omega_rad_s = 0;
    std::vector<FePointLoad> loads;
    std::vector<int> massNodes;  // 0-based mesh nodes of the point masses
    std::vector<double> masses;  // [kg]
};

// The mesh node at each point mass; refuses points that are not nodes.
void placePointMasses(const FeMesh& mesh, const Geometry& g,
                      const std::vector<FePointMass>& pointMasses, DeckSpec& spec) {
    const double tol = 1e-9 * std::max(g.a, g.c0);
    for (std::size_t k = 0; k < pointMasses.size(); ++k) {
        const FePointMass& p = pointMasses[k];
        if (!(p.mass_kg > 0) || !std::isfinite(p.mass_kg))
            bad("point mass " + std::to_string(k) + ": mass " + formatNumber(p.mass_kg) +
                " kg must be finite and > 0");
        if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m))
            bad("point mass " + std::to_string(k) + " at (" + formatNumber(p.x_m) + ", " +
                formatNumber(p.y_m) + ") m: the point must be finite");
        std::size_t best = 0;
        double dbest = std::numeric_limits<double>::infinity();
        for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
            const double d = std::hypot(mesh.nodes[n][0] - p.x_m, mesh.nodes[n][1] - p.y_m);
            if (d < dbest) {
                dbest = d;
                best = n;
            }
        }
        if (!(dbest <= tol))
            bad("point mass " + std::to_string(k) + " at (" + formatNumber(p.x_m) + ", " +
                formatNumber(p.y_m) + ") m is not a node of the mesh (nearest node (" +
                formatNumber(mesh.nodes[best][0]) + ", " + formatNumber(mesh.nodes[best][1]) +
                ") m, " + formatNumber(dbest) + " m away); allowed: a mesh node");
        spec.massNodes.push_back(int(best));
        spec.masses.push_back(p.mass_kg);
    }
}

void writeDeckImpl(std::ostream& out, const Geometry& g, const Material& m, const FeMesh& mesh,
                   const DeckSpec& spec) {
    using Kind = CalculixDriver::DeckKind;
    const bool quad = mesh.options.element == ShellElementType::S8R;
    out << std::setprecision(15);
    out << "** flexfold CalculixDriver deck (frame F: x span, y hinge line, z normal; SI)\n";
    out << "** planform: root chord " << g.c0 << " m, span " << g.a << " m, tan(LE) " << g.tanLE
        << ", tan(TE) " << g.tanTE << "\n";
    out << "** mesh: " << mesh.options.spanwiseElements << " x " << mesh.options.chordwiseElements
        << (quad ? " S8R" : " S4") << ", grading " << mesh.options.spanwiseGrading << " (span), "
        << mesh.options.chordwiseGrading << " (chord)\n";
    out << "*NODE, NSET=NALL\n";
    for (std::size_t k = 0; k < mesh.nodes.size(); ++k)
        out << k + 1 << ", " << mesh.nodes[k][0] << ", " << mesh.nodes[k][1] << ", 0\n";
    out << "*ELEMENT, TYPE=" << (quad ? "S8R" : "S4") << ", ELSET=EALL\n";
    for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
        out << e + 1;
        for (int n : mesh.elements[e]) out << ", " << n + 1;
        out << "\n";
    }
    out << "*NSET, NSET=NROOT\n";
    for (std::size_t k = 0; k < mesh.rootNodes.size(); ++k)
        out << mesh.rootNodes[k] + 1
            << ((k % 8 == 7 || k + 1 == mesh.rootNodes.size()) ? "\n" : ", ");
    out << "*MATERIAL, NAME=PLATE\n*ELASTIC\n"
        << m.youngsModulus_Pa << ", " << m.poissonRatio << "\n*DENSITY\n"
        << m.density_kg_m3 << "\n";
    out << "*SHELL SECTION, ELSET=EALL, MATERIAL=PLATE\n" << m.thickness_m << "\n";
    for (std::size_t k = 0; k < spec.massNodes.size(); ++k) {
        // ccx warns "no elastic constants" for the mass element's set: harmless.
        out << "*ELEMENT, TYPE=MASS, ELSET=EMASS" << k + 1 << "\n"
            << mesh.elements.size() + k + 1 << ", " << spec.massNodes[k] + 1 << "\n";
        out << "*MASS, ELSET=EMASS" << k + 1 << "\n" << spec.masses[k] << "\n";
    }
    out << "** clamped root edge: all six dofs of the root nodes\n";
    out << "*BOUNDARY\nNROOT, 1, 6\n";

    switch (spec.kind) {
        case Kind::Frequency:
            out << "*STEP\n*FREQUENCY\n" << spec.numModes << "\n";
            out << "*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
            break;
        case Kind::SpinFrequency: {
            const bool normal = spec.axis == SpinAxis::PlateNormal;
            out << "** steady spin " << spec.omega_rad_s << " rad/s about the "
                << (normal ? "plate normal (z axis)" : "hinge line (y axis)")
                << " through the origin\n";
            out << "*STEP, NLGEOM\n*STATIC\n1., 1.\n";
            out << "*DLOAD\nEALL, CENTRIF, " << spec.omega_rad_s * spec.omega_rad_s
                << ", 0., 0., 0., " << (normal ? "0., 0., 1." : "0., 1., 0.") << "\n";
            out << "*END STEP\n";
            out << "*STEP, PERTURBATION\n*FREQUENCY\n" << spec.numModes << "\n";
            out << "*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
            break;
        }
        case Kind::Static:
        case Kind::StaticNlgeom: {
            const bool nl = spec.kind == Kind::StaticNlgeom;
            out << (nl ? "*STEP, NLGEOM, INC=1000\n*STATIC\n0.1, 1., 1e-6, 0.1\n"
                       : "*STEP\n*STATIC\n");
            // Consistent nodal loads: F_k = N_k(xi, eta) F_z.
            std::vector<double> f(mesh.nodes.size(), 0.0);
            for (const FePointLoad& p : spec.loads) {
                const Location L = locate(g, mesh.options, p.x_m, p.y_m, "point load at");
                double N[8];
                shapeFunctions(quad, L.xi, L.eta, N);
                const auto& el = mesh.elements[L.element];
                for (std::size_t k = 0; k < el.size(); ++k) f[el[k]] += N[k] * p.forceZ_N;
            }
            out << "*CLOAD\n";
            bool any = false;
            for (std::size_t k = 0; k < f.size(); ++k)
                if (f[k] != 0) {
                    out << k + 1 << ", 3, " << f[k] << "\n";
                    any = true;
                }
            if (!any) out << "1, 3, 0.\n";
            out << "*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
            break;
        }
    }
}

// ------------------------------------------------------------ running ccx --
std::string tail(const fs::path& file, int lines) {
    std::ifstream in(file);
    std::vector<std::string> all;
    for (std::string l; std::getline(in, l);) all.push_back(l);
    std::string r;
    for (std::size_t k = all.size() > std::size_t(lines) ? all.size() - lines : 0; k < all.size();
         ++k)
        r += "  | " + all[k] + "\n";
    return r;
}

class WorkDirectory {
public:
    explicit WorkDirectory(const CalculixOptions& o) : keep_(o.keepWorkDirectory) {
        fs::path parent = o.workDirectoryParent.empty() ? fs::temp_directory_path()
                                                        : fs::path(o.workDirectoryParent);
        std::string templ = (parent / "flexfold-ccx-XXXXXX").string();
        std::vector<char> buf(templ.begin(), templ.end());
        buf.push_back('\0');
        if (!mkdtemp(buf.data()))
            throw std::runtime_error("CalculixDriver: cannot create a working directory under " +
                                     parent.string() + ": " + std::strerror(errno));
        path_ = buf.data();
    }
    ~WorkDirectory() {
        if (!keep_) {
            std::error_code ec;
            fs::remove_all(path_, ec);
        }
    }
    WorkDirectory(const WorkDirectory&) = delete;
    WorkDirectory& operator=(const WorkDirectory&) = delete;
    const fs::path& path() const { return path_; }
    void keep() { keep_ = true; }

private:
    fs::path path_;
    bool keep_;
};

// Runs `ccx -i job` in dir, output into dir/ccx.log, single-threaded (for
// determinism and a shared machine). Throws on a timeout or a ccx that cannot
// be started; returns the result otherwise.
ChildProcessResult runCcx(const std::string& exe, const fs::path& dir, double timeout_s) {
    ChildProcessOptions o;
    o.program = exe;
    o.arguments = {"-i", "job"};
    o.workingDirectory = dir.string();
    o.logFile = (dir / "ccx.log").string();
    o.environment = {"OMP_NUM_THREADS=1", "CCX_NPROC_EQUATION_SOLVER=1", "CCX_NPROC_STIFFNESS=1",
                     "CCX_NPROC_RESULTS=1"};
    o.timeout_s = timeout_s;
    const ChildProcessResult r = runChildProcess(o);
    if (r.ending == ChildProcessResult::Ending::TimedOut)
        throw std::runtime_error("CalculixDriver: ccx exceeded the timeout of " +
                                 formatNumber(timeout_s) +
                                 " s and was killed; deck and output kept in " + dir.string() +
                                 "\n" + tail(dir / "ccx.log", 15));
    if (r.ending == ChildProcessResult::Ending::NotStarted)
        throw std::runtime_error("CalculixDriver: " + r.message + "; deck kept in " + dir.string());
    return r;
}

// ------------------------------------------------------------- parsing -----
// The parts of job.dat the driver reads: the eigenvalue tables and the
// displacement blocks written by *NODE PRINT.
struct DatFile {
    std::vector<double> eigenvalues;                         // last table
    std::vector<std::vector<std::array<double, 3>>> blocks;  // displacement blocks, in order
    std::vector<double> blockTimes;                          // the step time of each block
};

bool startsWithWords(const std::string& line, const char* words) {
    const auto p = line.find_first_not_of(' ');
    return p != std::string::npos && line.compare(p, std::strlen(words), words) == 0;
}

DatFile parseDat(const fs::path& file, std::size_t numNodes) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("no results file " + file.string());
    DatFile d;
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        const std::string& l = lines[k];
        if (l.find("E I G E N V A L U E   O U T P U T") != std::string::npos) {
            d.eigenvalues.clear();
            // Skip to the first numeric row, then read rows "mode eig ...".
            std::size_t r = k + 1;
            for (; r < lines.size(); ++r) {
                std::istringstream s(lines[r]);
                int mode;
                double eig;
                if (s >> mode >> eig) break;
            }
            for (; r < lines.size(); ++r) {
                std::istringstream s(lines[r]);
                int mode;
                double eig;
                if (!(s >> mode >> eig)) break;
                if (mode != int(d.eigenvalues.size()) + 1) break;
                d.eigenvalues.push_back(eig);
            }
            k = r > 0 ? r - 1 : r;
        } else if (startsWithWords(l, "displacements (vx,vy,vz)")) {
            std::vector<std::array<double, 3>> u(numNodes, {0.0, 0.0, 0.0});
            const auto at = l.find("time");
            d.blockTimes.push_back(at == std::string::npos ? std::nan("")
                                                           : std::atof(l.c_str() + at + 4));
            std::size_t r = k + 1;
            while (r < lines.size() && lines[r].find_first_not_of(' ') == std::string::npos) ++r;
            std::size_t count = 0;
            for (; r < lines.size(); ++r) {
                std::istringstream s(lines[r]);
                long node;
                double ux, uy, uz;
                if (!(s >> node >> ux >> uy >> uz)) break;
                if (node >= 1 && std::size_t(node) <= numNodes) {
                    u[node - 1] = {ux, uy, uz};
                    ++count;
                }
            }
            if (count != numNodes)
                throw std::runtime_error("displacement block with " + std::to_string(count) +
                                         " of " + std::to_string(numNodes) + " nodes in " +
                                         file.string());
            d.blocks.push_back(std::move(u));
            k = r > 0 ? r - 1 : r;
        }
    }
    return d;
}

}  // namespace

// ===================================================================== API ==
void FeMeshOptions::validate() const {
    // One element across makes ccx's expanded S8R (C3D20R, one element
    // through the thickness) fail to converge under NLGEOM and garbles the
    // mid-surface in-plane displacements: at least two per direction.
    if (spanwiseElements < 2 || spanwiseElements > 400)
        bad("spanwise element count " + std::to_string(spanwiseElements) + " must be in [2, 400]");
    if (chordwiseElements < 2 || chordwiseElements > 400)
        bad("chordwise element count " + std::to_string(chordwiseElements) +
            " must be in [2, 400]");
    if (!(spanwiseGrading >= 0 && spanwiseGrading < 1))
        bad("spanwise grading " + formatNumber(spanwiseGrading) + " must be in [0, 1)");
    if (!(chordwiseGrading >= 0 && chordwiseGrading < 1))
        bad("chordwise grading " + formatNumber(chordwiseGrading) + " must be in [0, 1)");
    if (element != ShellElementType::S8R && element != ShellElementType::S4)
        bad("unknown shell element type (allowed: S8R, S4)");
}

FeMeshOptions FeMeshOptions::graded(int spanwise, int chordwise, double grading) {
    FeMeshOptions o;
    o.spanwiseElements = spanwise;
    o.chordwiseElements = chordwise;
    o.spanwiseGrading = o.chordwiseGrading = grading;
    o.validate();
    return o;
}

double calcModalAssurance(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size() || a.empty())
        throw std::invalid_argument("calcModalAssurance: shapes of sizes " +
                                    std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                    " (must be equal and non-zero)");
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        ab += a[k] * b[k];
        aa += a[k] * a[k];
        bb += b[k] * b[k];
    }
    return (aa > 0 && bb > 0) ? ab * ab / (aa * bb) : 0.0;
}

bool FeFrequencyResult::isOutOfPlane(int i) const {
    if (i < 0 || i >= int(inPlaneRatio.size()))
        bad("mode index " + std::to_string(i) + " must be in [0, " +
            std::to_string(int(inPlaneRatio.size()) - 1) + "]");
    return inPlaneRatio[i] < 1.0;
}

double FeFrequencyResult::evalModeW(int i, double x_m, double y_m) const {
    if (i < 0 || i >= int(modeShapeW.size()))
        bad("mode index " + std::to_string(i) + " must be in [0, " +
            std::to_string(int(modeShapeW.size()) - 1) + "]");
    const Geometry g = checkedGeometry(mesh.planform);
    const Location L = locate(g, mesh.options, x_m, y_m, "mode-shape point");
    double N[8];
    const auto& el = mesh.elements[L.element];
    shapeFunctions(el.size() == 8, L.xi, L.eta, N);
    double w = 0;
    for (std::size_t k = 0; k < el.size(); ++k) w += N[k] * modeShapeW[i][el[k]];
    return w;
}

FeMesh CalculixDriver::buildMesh(const Planform& planform, const FeMeshOptions& o) {
    const Geometry g = checkedGeometry(planform);
    o.validate();
    FeMesh mesh;
    mesh.planform = planform;
    mesh.options = o;
    const int nx = o.spanwiseElements, ny = o.chordwiseElements;
    const bool quad = o.element == ShellElementType::S8R;
    const int f = quad ? 2 : 1;  // grid points per element edge
    const int NI = f * nx + 1, NJ = f * ny + 1;
    // Grid lines in (s, t): element boundaries, and for S8R the mid-side
    // lines halfway between them, so every element is a rectangle in (s, t)
    // and its isoparametric map is the planform's bilinear map (exact).
    const auto gridLines = [&](int n, double grading, bool bothEnds) {
        const std::vector<double> u = breakpoints(n, grading, bothEnds);
        std::vector<double> lines;
        for (int k = 0; k <= n; ++k) {
            if (quad && k > 0) lines.push_back(0.5 * (u[k - 1] + u[k]));
            lines.push_back(u[k]);
        }
        return lines;
    };
    const std::vector<double> S = gridLines(nx, o.spanwiseGrading, false);
    const std::vector<double> T = gridLines(ny, o.chordwiseGrading, true);
    std::vector<int> id(std::size_t(NI) * NJ, -1);
    for (int I = 0; I < NI; ++I)
        for (int J = 0; J < NJ; ++J) {
            if (quad && (I % 2 == 1) && (J % 2 == 1)) continue;  // no centre nodes
            double x, y;
            g.map(S[I], T[J], x, y);
            id[std::size_t(I) * NJ + J] = int(mesh.nodes.size());
            mesh.nodes.emplace_back(x, y);
            if (I == 0) mesh.rootNodes.push_back(id[std::size_t(I) * NJ + J]);
        }
    const auto n = [&](int I, int J) { return id[std::size_t(I) * NJ + J]; };
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            const int I = f * i, J = f * j;
            // Counter-clockwise in (x, y): the shell normal is +z.
            std::vector<int> el{n(I, J), n(I + f, J), n(I + f, J + f), n(I, J + f)};
            if (quad) {
                el.push_back(n(I + 1, J));
                el.push_back(n(I + 2, J + 1));
                el.push_back(n(I + 1, J + 2));
                el.push_back(n(I, J + 1));
            }
            mesh.elements.push_back(std::move(el));
        }
    return mesh;
}

void CalculixDriver::writeDeck(std::ostream& out, DeckKind kind, const Planform& planform,
                               const Material& material, const FeMeshOptions& meshOptions,
                               int numModes, SpinAxis axis, double omega_rad_s,
                               const std::vector<FePointLoad>& loads,
                               const std::vector<FePointMass>& pointMasses) {
    const Geometry g = checkedGeometry(planform);
    checkMaterial(material);
    if (kind == DeckKind::Frequency || kind == DeckKind::SpinFrequency) checkModes(numModes);
    if (!std::isfinite(omega_rad_s) || omega_rad_s < 0)
        bad("spin rate " + formatNumber(omega_rad_s) + " rad/s must be finite and >= 0");
    if (axis != SpinAxis::HingeLine && axis != SpinAxis::PlateNormal)
        bad("unknown spin axis (allowed: HingeLine, PlateNormal)");
    for (const FePointLoad& p : loads)
        if (!std::isfinite(p.forceZ_N))
            bad("point load " + formatNumber(p.forceZ_N) + " N must be finite");
    const FeMesh mesh = buildMesh(planform, meshOptions);
    DeckSpec spec{kind, numModes, axis, omega_rad_s, loads, {}, {}};
    placePointMasses(mesh, g, pointMasses, spec);
    writeDeckImpl(out, g, material, mesh, spec);
}

// ------------------------------------------------------------- driver ------
CalculixDriver::CalculixDriver(const CalculixOptions& options) : options_(options) {
    if (!std::isfinite(options_.timeout_s) || options_.timeout_s <= 0)
        bad("timeout " + formatNumber(options_.timeout_s) + " s must be > 0");
}

std::string CalculixDriver::findExecutable(const std::string& configured) {
    return findProgram(configured.empty() ? "ccx" : configured);
}

bool CalculixDriver::isAvailable() {
    return !findExecutable().empty();
}

namespace {

// Writes the deck, runs ccx, parses job.dat. On any failure, keeps the
// directory and throws std::runtime_error naming it.
DatFile runDeck(const CalculixOptions& opt, const Geometry& g, const Material& m,
                const FeMesh& mesh, const DeckSpec& spec) {
    const std::string exe = CalculixDriver::findExecutable(opt.executable);
    if (exe.empty())
        throw std::runtime_error(
            "CalculixDriver: CalculiX 'ccx' " +
            (opt.executable.empty()
                 ? std::string("was not found on PATH")
                 : "'" + opt.executable + "' was not found or is not executable") +
            " (install the Debian package calculix-ccx: apt-get install calculix-ccx)");
    WorkDirectory dir(opt);
    {
        std::ofstream deck(dir.path() / "job.inp");
        writeDeckImpl(deck, g, m, mesh, spec);
        if (!deck)
            throw std::runtime_error("CalculixDriver: cannot write " +
                                     (dir.path() / "job.inp").string());
    }
    ChildProcessResult run;
    try {
        run = runCcx(exe, dir.path(), opt.timeout_s);
    } catch (...) {
        dir.keep();
        throw;
    }
    const fs::path log = dir.path() / "ccx.log";
    // ccx 2.20 exits 0 even after some *ERROR messages; check its log too.
    std::string errorLine;
    {
        std::ifstream in(log);
        for (std::string l; std::getline(in, l);)
            if (l.find("*ERROR") != std::string::npos && errorLine.empty()) errorLine = l;
    }
    if (!run.succeeded() || !errorLine.empty()) {
        dir.keep();
        std::string what = "reported an error";
        if (run.ending == ChildProcessResult::Ending::Exited && run.exitCode != 0)
            what = "exited with code " + std::to_string(run.exitCode);
        else if (run.ending == ChildProcessResult::Ending::KilledBySignal)
            what = "was killed by signal " + std::to_string(run.signal);
        throw std::runtime_error(
            "CalculixDriver: ccx " + what + "; deck and output kept in " + dir.path().string() +
            "\n" + (errorLine.empty() ? "" : "  " + errorLine + "\n") + tail(log, 15));
    }
    try {
        DatFile d = parseDat(dir.path() / "job.dat", mesh.nodes.size());
        return d;
    } catch (const std::exception& e) {
        dir.keep();
        throw std::runtime_error(std::string("CalculixDriver: cannot read ccx's results (") +
                                 e.what() + "); deck and output kept in " + dir.path().string() +
                                 "\n" + tail(log, 15));
    }
}

double macOfShapes(const std::vector<SimTK::Vec3>& a, const std::vector<SimTK::Vec3>& b) {
    std::vector<double> A, B;
    A.reserve(3 * a.size());
    B.reserve(3 * b.size());
    for (const SimTK::Vec3& v : a) A.insert(A.end(), {v[0], v[1], v[2]});
    for (const SimTK::Vec3& v : b) B.insert(B.end(), {v[0], v[1], v[2]});
    return calcModalAssurance(A, B);
}

FeFrequencyResult toFrequencyResult(const DatFile& d, const FeMesh& mesh, int numModes,
                                    const std::string& where) {
    const int n = int(d.eigenvalues.size());
    if (n < numModes)
        throw std::runtime_error("CalculixDriver: ccx returned " + std::to_string(n) + " of " +
                                 std::to_string(numModes) + " requested eigenvalues (" + where +
                                 ")");
    if (int(d.blocks.size()) < n)
        throw std::runtime_error("CalculixDriver: ccx printed " + std::to_string(d.blocks.size()) +
                                 " mode shapes for " + std::to_string(n) + " eigenvalues (" +
                                 where + ")");
    FeFrequencyResult r;
    r.mesh = mesh;
    const std::size_t first = d.blocks.size() - std::size_t(n);  // the frequency step's blocks
    for (int i = 0; i < numModes; ++i) {
        const double lam = d.eigenvalues[i];
        r.eigenvalue_rad2_s2.push_back(lam);
        const double om = std::sqrt(std::max(lam, 0.0));
        r.omega_rad_s.push_back(om);
        r.frequencies_Hz.push_back(om / (2 * kPi));
        const auto& u = d.blocks[first + i];
        std::vector<double> w(u.size());
        std::vector<SimTK::Vec3> U(u.size());
        double wmax = 0, pmax = 0;
        for (std::size_t k = 0; k < u.size(); ++k) {
            w[k] = u[k][2];
            U[k] = SimTK::Vec3(u[k][0], u[k][1], u[k][2]);
            wmax = std::max(wmax, std::abs(u[k][2]));
            pmax = std::max(pmax, std::hypot(u[k][0], u[k][1]));
        }
        r.modeShapeW.push_back(std::move(w));
        r.modeShapes.push_back(std::move(U));
        r.inPlaneRatio.push_back(wmax > 0 ? pmax / wmax : std::numeric_limits<double>::infinity());
    }
    return r;
}

}  // namespace

FeFrequencyResult CalculixDriver::calcFrequencies(const Planform& planform,
                                                  const Material& material, int numModes,
                                                  const FeMeshOptions& meshOptions,
                                                  const std::vector<FePointMass>& masses) const {
    const Geometry g = checkedGeometry(planform);
    checkMaterial(material);
    checkModes(numModes);
    const FeMesh mesh = buildMesh(planform, meshOptions);
    DeckSpec spec{DeckKind::Frequency, numModes, SpinAxis::HingeLine, 0.0, {}, {}, {}};
    placePointMasses(mesh, g, masses, spec);
    const DatFile d = runDeck(options_, g, material, mesh, spec);
    return toFrequencyResult(d, mesh, numModes, "frequency step");
}

FeFrequencyResult CalculixDriver::calcFrequenciesUnderSpin(const Planform& planform,
                                                           const Material& material, int numModes,
                                                           const FeMeshOptions& meshOptions,
                                                           SpinAxis axis,
                                                           double omega_rad_s) const {
    const Geometry g = checkedGeometry(planform);
    checkMaterial(material);
    checkModes(numModes);
    if (!std::isfinite(omega_rad_s) || omega_rad_s < 0)
        bad("spin rate " + formatNumber(omega_rad_s) + " rad/s must be finite and >= 0");
    if (axis != SpinAxis::HingeLine && axis != SpinAxis::PlateNormal)
        bad("unknown spin axis (allowed: HingeLine, PlateNormal)");
    const FeMesh mesh = buildMesh(planform, meshOptions);
    DeckSpec spec{DeckKind::SpinFrequency, numModes, axis, omega_rad_s, {}};
    const DatFile d = runDeck(options_, g, material, mesh, spec);
    FeFrequencyResult r = toFrequencyResult(d, mesh, numModes, "perturbation frequency step");
    r.spin_rad_s = omega_rad_s;
    return r;
}

FeStiffeningResult CalculixDriver::calcStiffeningSlopes(
    const Planform& planform, const Material& material, int numModes,
    const FeMeshOptions& meshOptions, SpinAxis axis, const std::vector<double>& spinRatios) const {
    checkModes(numModes);
    if (spinRatios.empty()) bad("at least one spin ratio Omega/omega_1 is needed");
    for (double q : spinRatios)
        if (!std::isfinite(q) || q <= 0 || q > 5)
            bad("spin ratio Omega/omega_1 " + formatNumber(q) + " must be in (0, 5]");
    // Extra modes give the shape matching room when modes cross.
    const int extra = std::min(200, numModes + std::max(2, numModes / 2));
    FeStiffeningResult res;
    res.axis = axis;
    res.unspun = calcFrequencies(planform, material, extra, meshOptions);
    const FeFrequencyResult& base = res.unspun;
    const double w1 = base.omega_rad_s.front();
    res.spinRates_rad_s.push_back(0.0);
    res.omega2_rad2_s2.emplace_back(base.eigenvalue_rad2_s2.begin(),
                                    base.eigenvalue_rad2_s2.begin() + numModes);
    res.matchedIndex.emplace_back();
    res.matchedMac.emplace_back();
    for (int i = 0; i < numModes; ++i) {
        res.matchedIndex.back().push_back(i);
        res.matchedMac.back().push_back(1.0);
    }
    for (double q : spinRatios) {
        const double W = q * w1;
        const FeFrequencyResult spun =
            calcFrequenciesUnderSpin(planform, material, extra, meshOptions, axis, W);
        std::vector<double> w2(numModes);
        std::vector<int> idx(numModes);
        std::vector<double> mac(numModes);
        std::vector<bool> used(spun.modeShapeW.size(), false);
        for (int i = 0; i < numModes; ++i) {
            int best = -1;
            double bestMac = -1;
            for (std::size_t k = 0; k < spun.modeShapeW.size(); ++k) {
                if (used[k]) continue;
                const double m = macOfShapes(base.modeShapes[i], spun.modeShapes[k]);
                if (m > bestMac) {
                    bestMac = m;
                    best = int(k);
                }
            }
            used[best] = true;
            idx[i] = best;
            mac[i] = bestMac;
            w2[i] = spun.eigenvalue_rad2_s2[best];
        }
        res.spinRates_rad_s.push_back(W);
        res.omega2_rad2_s2.push_back(w2);
        res.matchedIndex.push_back(idx);
        res.matchedMac.push_back(mac);
    }
    // Least-squares line omega_i^2 = A + k Omega^2 through all spin rates.
    const std::size_t J = res.spinRates_rad_s.size();
    for (int i = 0; i < numModes; ++i) {
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (std::size_t j = 0; j < J; ++j) {
            const double X = res.spinRates_rad_s[j] * res.spinRates_rad_s[j];
            const double Y = res.omega2_rad2_s2[j][i];
            sx += X;
            sy += Y;
            sxx += X * X;
            sxy += X * Y;
        }
        const double k = (J * sxy - sx * sy) / (J * sxx - sx * sx);
        const double A = (sy - k * sx) / J;
        double resid = 0;
        for (std::size_t j = 0; j < J; ++j) {
            const double X = res.spinRates_rad_s[j] * res.spinRates_rad_s[j];
            resid = std::max(resid, std::abs(res.omega2_rad2_s2[j][i] - A - k * X));
        }
        res.omega0_rad_s.push_back(base.omega_rad_s[i]);
        res.slope.push_back(k);
        res.fitResidual.push_back(resid / res.omega2_rad2_s2[0][i]);
    }
    return res;
}

FeStaticResult CalculixDriver::calcStaticDeflection(const Planform& planform,
                                                    const Material& material,
                                                    const FeMeshOptions& meshOptions,
                                                    const std::vector<FePointLoad>& loads,
                                                    const std::vector<SimTK::Vec2>& outputPoints,
                                                    bool nlgeom) const {
    const Geometry g = checkedGeometry(planform);
    checkMaterial(material);
    if (loads.empty()) bad("at least one point load is needed");
    for (const FePointLoad& p : loads)
        if (!std::isfinite(p.forceZ_N))
            bad("point load " + formatNumber(p.forceZ_N) + " N must be finite");
    const FeMesh mesh = buildMesh(planform, meshOptions);
    std::vector<Location> where;
    for (const SimTK::Vec2& p : outputPoints)
        where.push_back(locate(g, meshOptions, p[0], p[1], "output point"));
    DeckSpec spec{nlgeom ? DeckKind::StaticNlgeom : DeckKind::Static, 1, SpinAxis::HingeLine, 0.0,
                  loads};
    const DatFile d = runDeck(options_, g, material, mesh, spec);
    if (d.blocks.empty() || !(std::abs(d.blockTimes.back() - 1.0) < 1e-9))
        throw std::runtime_error(
            "CalculixDriver: ccx did not complete the static step (last printed step time " +
            (d.blockTimes.empty() ? std::string("none") : formatNumber(d.blockTimes.back())) +
            ", expected 1)");
    FeStaticResult r;
    r.mesh = mesh;
    r.nlgeom = nlgeom;
    for (const auto& u : d.blocks.back()) r.nodeDisplacementZ_m.push_back(u[2]);
    const bool quad = meshOptions.element == ShellElementType::S8R;
    for (const Location& L : where) {
        double N[8];
        shapeFunctions(quad, L.xi, L.eta, N);
        const auto& el = mesh.elements[L.element];
        double w = 0;
        for (std::size_t k = 0; k < el.size(); ++k) w += N[k] * r.nodeDisplacementZ_m[el[k]];
        r.displacementZ_m.push_back(w);
    }
    return r;
}

}  // namespace flexfold
