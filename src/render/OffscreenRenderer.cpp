#include "flexfold/render/OffscreenRenderer.h"

#include "render/internal/BitmapFont.h"
#include "render/internal/Scene.h"
#include "render/internal/SceneBuilder.h"

// libOSMesa alone supplies the GL entry points (see the header).
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace flexfold {

namespace {

constexpr int kMaxImageSide = 8192;
constexpr int kMaxBufferSide = 16384;

std::string fmt(double x) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", x);
    return buf;
}

void checkColor(const SimTK::Vec3& c, const char* who) {
    for (int k = 0; k < 3; ++k) {
        if (!(c[k] >= 0 && c[k] <= 1)) {
            throw std::invalid_argument(std::string(who) + ": colour component " + fmt(c[k]) +
                                        " is outside the allowed range [0, 1]");
        }
    }
}

void checkSize(int w, int h, int aa, const char* who) {
    if (w < 1 || w > kMaxImageSide || h < 1 || h > kMaxImageSide) {
        throw std::invalid_argument(std::string(who) + ": image size " + std::to_string(w) + " x " +
                                    std::to_string(h) + " is not allowed (each side in [1, " +
                                    std::to_string(kMaxImageSide) + "])");
    }
    if (aa < 1 || aa > 4) {
        throw std::invalid_argument(std::string(who) + ": antialiasing factor " +
                                    std::to_string(aa) + " is outside the allowed range [1, 4]");
    }
    if (w * aa > kMaxBufferSide || h * aa > kMaxBufferSide) {
        throw std::invalid_argument(std::string(who) + ": supersampled size " +
                                    std::to_string(w * aa) + " x " + std::to_string(h * aa) +
                                    " exceeds OSMesa's limit of " + std::to_string(kMaxBufferSide) +
                                    " per side; use a smaller antialiasing factor");
    }
}

// 1-2-5 step close to x.
double niceStep(double x) {
    if (!(x > 0)) return 1.0;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    if (m < 1.5) return p;
    if (m < 3.5) return 2 * p;
    if (m < 7.5) return 5 * p;
    return 10 * p;
}

double smoothstep(double a, double b, double x) {
    const double t = std::min(1.0, std::max(0.0, (x - a) / (b - a)));
    return t * t * (3 - 2 * t);
}

std::string formatNumber(double v) {
    if (std::abs(v) < 1e-300) return "0";
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.3g", v);
    return buf;
}

}  // namespace

// ====================================================================== Impl
class OffscreenRenderer::Impl {
public:
    int width, height, aa;
    SimTK::Vec3 bgTop, bgBottom;
    Camera camera = Camera::isometric();
    Lighting lighting;
    GroundGrid grid;
    ScalarColoring coloring;
    internal::BuildOptions build;
    std::string caption;
    internal::Warnings warnings;
    internal::MeshFileCache meshCache;
    std::vector<SimTK::DecorativeGeometry> extraDecorations;
    std::vector<std::shared_ptr<SimTK::DecorationGenerator>> generators;
    std::vector<std::shared_ptr<const SurfaceSource>> sources;

    OSMesaContext ctx = nullptr;
    std::vector<unsigned char> buffer;
    internal::Scene scene;
    internal::LineBuffer gridLines;
    CameraView lastView;
    SimTK::Vec2 lastRange{0, 0};
    // setFreezeAutomaticView(): the first frame's automatic choices, reused.
    struct GridPlacement {
        double step = 1, half = 1, cb = 0, cc = 0, h = 0;
    } placement;
    AutomaticView autoView = AutomaticView::EveryFrame;
    bool frozenValid = false;  // Frozen: frozenView and placement; Growing: the box
    CameraView frozenView;
    SimTK::Vec3 grownLo{0}, grownHi{0};

    Impl(int w, int h, int a, const SimTK::Vec3& bg)
        : width(w), height(h), aa(a), bgTop(bg), bgBottom(bg) {}

    ~Impl() {
        if (ctx) {
            if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
            OSMesaDestroyContext(ctx);
        }
    }

    Image draw(const SimTK::SimbodyMatterSubsystem* matter, const SimTK::State* state,
               const SimTK::Array_<SimTK::DecorativeGeometry>& geometry,
               const std::vector<ShadedSurface>& surfaces, const SimTK::Transform& X_GB);

private:
    void computeScalarRange(const std::vector<ShadedSurface>& surfaces);
    void buildGrid(SimTK::Vec3 lo, SimTK::Vec3 hi);
    void makeCurrent();
    void drawBackground();
    void setUpLights();
    void drawTriangles(const internal::TriangleBuffer& tris);
    void drawTransparent(const CameraView& view);
    void drawLines(const internal::LineBuffer& lines);
    void drawPoints();
    void drawOverlay(const CameraView& view);
    void drawText(const std::string& text, double x, double y, double scale,
                  const SimTK::Vec3& color);
    // Output pixels per font pixel for a wanted scale: a whole number of
    // supersampled pixels (crisp glyphs), at least one output pixel.
    double textScale(double wanted) const {
        return std::max(static_cast<double>(aa), std::round(wanted * aa)) / aa;
    }
    Image readBack();
    // Line widths and point sizes are given for images up to 600 px high
    // and grow with the image so that large frames keep visible edges.
    double lineScale() const { return std::max(1.0, height / 600.0); }
};

void OffscreenRenderer::Impl::computeScalarRange(const std::vector<ShadedSurface>& surfaces) {
    double lo = 1e300, hi = -1e300, amax = 0;
    bool any = false;
    for (const auto& s : surfaces) {
        for (double v : s.scalar) {
            if (!std::isfinite(v)) continue;
            any = true;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            amax = std::max(amax, std::abs(v));
        }
    }
    switch (coloring.range) {
        case ScalarColoring::Range::Fixed:
            build.scalarMin = coloring.fixedMin;
            build.scalarMax = coloring.fixedMax;
            break;
        case ScalarColoring::Range::MinMax:
            if (!any) {
                lo = 0;
                hi = 0;
            }
            if (hi - lo <= 0) {
                const double pad = std::max(1e-12, std::abs(hi) * 1e-6);
                lo -= pad;
                hi += pad;
            }
            build.scalarMin = lo;
            build.scalarMax = hi;
            break;
        case ScalarColoring::Range::Symmetric:
        default:
            if (!(amax > 0)) amax = 1e-12;
            build.scalarMin = -amax;
            build.scalarMax = amax;
            break;
    }
    build.colorMap = static_cast<int>(coloring.map);
    lastRange = any ? SimTK::Vec2(build.scalarMin, build.scalarMax) : SimTK::Vec2(0, 0);
}

void OffscreenRenderer::Impl::buildGrid(SimTK::Vec3 lo, SimTK::Vec3 hi) {
    gridLines.clear();
    if (!grid.show) return;
    const int a = grid.normalAxis;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    if (lo[0] > hi[0]) {
        lo = SimTK::Vec3(-0.5);
        hi = SimTK::Vec3(0.5);
    }
    if (!(autoView == AutomaticView::Frozen && frozenValid)) {
        const double extent = std::max({hi[b] - lo[b], hi[c] - lo[c], 0.2 * (hi[a] - lo[a]), 1e-3});
        placement.step = grid.spacing_m > 0 ? grid.spacing_m : niceStep(extent / 8);
        placement.half =
            std::ceil((0.75 * extent + 2 * placement.step) / placement.step) * placement.step;
        placement.cb = std::round(0.5 * (lo[b] + hi[b]) / placement.step) * placement.step;
        placement.cc = std::round(0.5 * (lo[c] + hi[c]) / placement.step) * placement.step;
        placement.h = grid.autoHeight ? lo[a] - 0.01 * extent : grid.height_m;
    }
    const double step = placement.step, half = placement.half, cb = placement.cb, cc = placement.cc;
    const double h = placement.h;
    const int nLines = static_cast<int>(std::lround(half / step));
    const int pieces = 16;
    auto alphaAt = [&](double u, double v) {
        const double r = std::sqrt(u * u + v * v) / half;
        return grid.opacity * (1.0 - smoothstep(0.45, 1.0, r));
    };
    for (int dir = 0; dir < 2; ++dir) {
        for (int i = -nLines; i <= nLines; ++i) {
            const double off = i * step;
            const long long absIndex = std::llround(((dir == 0 ? cb : cc) + off) / step);
            const bool major = absIndex % 5 == 0;
            const double strength = major ? 1.0 : 0.55;
            const SimTK::Vec3 col = major ? 0.8 * grid.color : grid.color;
            for (int k = 0; k < pieces; ++k) {
                const double t0 = -half + 2 * half * k / pieces;
                const double t1 = -half + 2 * half * (k + 1) / pieces;
                SimTK::Vec3 p0, p1;
                p0[a] = p1[a] = h;
                double u0, v0, u1, v1;
                if (dir == 0) {
                    u0 = u1 = off;
                    v0 = t0;
                    v1 = t1;
                } else {
                    v0 = v1 = off;
                    u0 = t0;
                    u1 = t1;
                }
                p0[b] = cb + u0;
                p0[c] = cc + v0;
                p1[b] = cb + u1;
                p1[c] = cc + v1;
                const double a0 = strength * alphaAt(u0, v0), a1 = strength * alphaAt(u1, v1);
                if (a0 <= 0.002 && a1 <= 0.002) continue;
                for (int q = 0; q < 3; ++q) gridLines.position.push_back(static_cast<float>(p0[q]));
                for (int q = 0; q < 3; ++q) gridLines.position.push_back(static_cast<float>(p1[q]));
                for (int q = 0; q < 3; ++q) gridLines.color.push_back(static_cast<float>(col[q]));
                gridLines.color.push_back(static_cast<float>(a0));
                for (int q = 0; q < 3; ++q) gridLines.color.push_back(static_cast<float>(col[q]));
                gridLines.color.push_back(static_cast<float>(a1));
                gridLines.width.push_back(major ? 1.25f : 1.0f);
            }
        }
    }
}

void OffscreenRenderer::Impl::makeCurrent() {
    if (!ctx) {
        ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
        if (!ctx) {
            throw std::runtime_error(
                "OffscreenRenderer: OSMesaCreateContextExt failed (is libOSMesa installed, and is "
                "the program linked against libOSMesa only, not libGL?)");
        }
    }
    const int W = width * aa, H = height * aa;
    // Reallocated only when the size changes; GL clears it every frame.
    if (buffer.size() != static_cast<size_t>(W) * H * 4) {
        buffer.clear();
        buffer.shrink_to_fit();
        buffer.resize(static_cast<size_t>(W) * H * 4);
    }
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H)) {
        throw std::runtime_error("OffscreenRenderer: OSMesaMakeCurrent failed for a " +
                                 std::to_string(W) + " x " + std::to_string(H) + " buffer");
    }
    OSMesaPixelStore(OSMESA_Y_UP, 1);  // row 0 of the buffer is the bottom row
    if (!glGetString(GL_VERSION)) {
        throw std::runtime_error(
            "OffscreenRenderer: glGetString returned null; the program is probably linked "
            "against libGL as well as libOSMesa (link libOSMesa alone)");
    }
    glViewport(0, 0, W, H);
}

void OffscreenRenderer::Impl::drawBackground() {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glBegin(GL_QUADS);
    glColor3d(bgBottom[0], bgBottom[1], bgBottom[2]);
    glVertex2d(-1, -1);
    glVertex2d(1, -1);
    glColor3d(bgTop[0], bgTop[1], bgTop[2]);
    glVertex2d(1, 1);
    glVertex2d(-1, 1);
    glEnd();
}

void OffscreenRenderer::Impl::setUpLights() {
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();  // light directions are given in camera coordinates
    auto setLight = [](GLenum light, const SimTK::Vec3& dir, const SimTK::Vec3& color,
                       double spec) {
        const double n = dir.norm() > 0 ? dir.norm() : 1.0;
        const GLfloat pos[4] = {static_cast<GLfloat>(dir[0] / n), static_cast<GLfloat>(dir[1] / n),
                                static_cast<GLfloat>(dir[2] / n), 0.0f};
        const GLfloat diffuse[4] = {static_cast<GLfloat>(color[0]), static_cast<GLfloat>(color[1]),
                                    static_cast<GLfloat>(color[2]), 1.0f};
        const GLfloat specular[4] = {static_cast<GLfloat>(spec), static_cast<GLfloat>(spec),
                                     static_cast<GLfloat>(spec), 1.0f};
        const GLfloat zero[4] = {0, 0, 0, 1};
        glLightfv(light, GL_POSITION, pos);
        glLightfv(light, GL_DIFFUSE, diffuse);
        glLightfv(light, GL_SPECULAR, specular);
        glLightfv(light, GL_AMBIENT, zero);
        glEnable(light);
    };
    setLight(GL_LIGHT0, lighting.keyDirection_C, lighting.keyColor, lighting.specular);
    setLight(GL_LIGHT1, lighting.fillDirection_C, lighting.fillColor, 0.0);
    const GLfloat amb[4] = {static_cast<GLfloat>(lighting.ambient[0]),
                            static_cast<GLfloat>(lighting.ambient[1]),
                            static_cast<GLfloat>(lighting.ambient[2]), 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    const GLfloat white[4] = {1, 1, 1, 1};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, white);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS,
                static_cast<GLfloat>(std::min(128.0, std::max(1.0, lighting.shininess))));
    glEnable(GL_NORMALIZE);
    glShadeModel(GL_SMOOTH);
}

void OffscreenRenderer::Impl::drawTriangles(const internal::TriangleBuffer& tris) {
    if (tris.size() == 0) return;
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, tris.position.data());
    glNormalPointer(GL_FLOAT, 0, tris.normal.data());
    glColorPointer(4, GL_FLOAT, 0, tris.color.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tris.size() * 3));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
}

void OffscreenRenderer::Impl::drawTransparent(const CameraView& view) {
    const internal::TriangleBuffer& t = scene.transparent;
    const size_t n = t.size();
    if (n == 0) return;
    const SimTK::Vec3 f = view.getForward();
    std::vector<double> depth(n);
    for (size_t i = 0; i < n; ++i) {
        const float* p = &t.position[9 * i];
        const SimTK::Vec3 c((p[0] + p[3] + p[6]) / 3.0, (p[1] + p[4] + p[7]) / 3.0,
                            (p[2] + p[5] + p[8]) / 3.0);
        depth[i] = SimTK::dot(c - view.eye_G, f);
    }
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return depth[a] > depth[b]; });
    internal::TriangleBuffer sorted;
    sorted.position.reserve(t.position.size());
    sorted.normal.reserve(t.normal.size());
    sorted.color.reserve(t.color.size());
    for (size_t i : order) {
        sorted.position.insert(sorted.position.end(), &t.position[9 * i], &t.position[9 * i] + 9);
        sorted.normal.insert(sorted.normal.end(), &t.normal[9 * i], &t.normal[9 * i] + 9);
        sorted.color.insert(sorted.color.end(), &t.color[12 * i], &t.color[12 * i] + 12);
    }
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    drawTriangles(sorted);
    glDepthMask(GL_TRUE);
}

void OffscreenRenderer::Impl::drawLines(const internal::LineBuffer& lines) {
    if (lines.size() == 0) return;
    std::set<float> widths(lines.width.begin(), lines.width.end());
    std::vector<float> pos, col;
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    for (float w : widths) {
        pos.clear();
        col.clear();
        for (size_t i = 0; i < lines.size(); ++i) {
            if (lines.width[i] != w) continue;
            pos.insert(pos.end(), &lines.position[6 * i], &lines.position[6 * i] + 6);
            col.insert(col.end(), &lines.color[8 * i], &lines.color[8 * i] + 8);
        }
        glLineWidth(std::max(1.0f, w * static_cast<float>(aa * lineScale())));
        glVertexPointer(3, GL_FLOAT, 0, pos.data());
        glColorPointer(4, GL_FLOAT, 0, col.data());
        glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(pos.size() / 3));
    }
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
}

void OffscreenRenderer::Impl::drawPoints() {
    const internal::PointBuffer& p = scene.points;
    if (p.size.empty()) return;
    glEnable(GL_POINT_SMOOTH);
    for (size_t i = 0; i < p.size.size(); ++i) {
        glPointSize(std::max(1.0f, p.size[i] * static_cast<float>(aa * lineScale())));
        glBegin(GL_POINTS);
        glColor4f(p.color[4 * i], p.color[4 * i + 1], p.color[4 * i + 2], p.color[4 * i + 3]);
        glVertex3f(p.position[3 * i], p.position[3 * i + 1], p.position[3 * i + 2]);
        glEnd();
    }
    glDisable(GL_POINT_SMOOTH);
}

// Text at (x, y) = top-left corner in output pixels (y from the top).
void OffscreenRenderer::Impl::drawText(const std::string& text, double x, double y, double scale,
                                       const SimTK::Vec3& color) {
    std::vector<std::pair<int, int>> pix;
    internal::layoutText(text, pix);
    const double s = scale * aa;
    const double H = height * aa;
    const double x0 = std::round(x * aa), y0 = std::round(y * aa);
    glColor3d(color[0], color[1], color[2]);
    glBegin(GL_QUADS);
    for (const auto& q : pix) {
        const double px = x0 + q.first * s;
        const double pyTop = y0 + q.second * s;
        glVertex2d(px, H - pyTop - s);
        glVertex2d(px + s, H - pyTop - s);
        glVertex2d(px + s, H - pyTop);
        glVertex2d(px, H - pyTop);
    }
    glEnd();
}

void OffscreenRenderer::Impl::drawOverlay(const CameraView& view) {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glDisable(GL_BLEND);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, width * aa, 0, height * aa, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    // Text grows with the image: a glyph (7 font pixels) is about 4% of the
    // image height, so captions stay legible in thumbnails and contact sheets.
    const double k = textScale(height / 175.0);
    const double margin = 6.0 * k;
    // Caption and screen text lines shrink (not below one pixel per font
    // pixel) to fit the image's width.
    auto fitted = [&](const std::string& text, double wanted) {
        const int columns = internal::measureText(text).first;
        const double room = (width - 2 * margin) * aa;  // supersampled pixels
        const double fits = columns > 0 ? std::floor(room / columns) / aa : wanted;
        return std::max(1.0, std::min(textScale(wanted), fits));
    };
    // Labels anchored in the scene.
    for (const auto& t : scene.texts) {
        if (t.screen) continue;
        SimTK::Vec2 px;
        if (!view.project(t.anchor_G, width, height, px)) continue;
        const double s = textScale(k * t.scale);
        drawText(t.text, px[0] + s, px[1] - (internal::kGlyphHeight + 1) * s, s, t.color);
    }
    // Caption and screen texts, stacked from the top-left.
    double y = margin;
    if (!caption.empty()) {
        const double s = fitted(caption, k);
        drawText(caption, margin, y, s, SimTK::Vec3(0.08));
        y += internal::measureText(caption).second * s + 2 * s;
    }
    for (const auto& t : scene.texts) {
        if (!t.screen) continue;
        const double s = fitted(t.text, k * t.scale);
        drawText(t.text, margin, y, s, t.color);
        y += internal::measureText(t.text).second * s + 2 * s;
    }
    // Colour bar at the right edge: max at the top, min at the bottom.
    if (scene.hasSurfaceScalars && coloring.showColorBar) {
        const double A = aa;
        const double barW = 8.0 * k;
        const double barH = std::max(20.0, 0.42 * height);
        const double x1 = width - margin - 2.0 * k;
        const double x0 = x1 - barW;
        const double yTop = 0.5 * (height - barH) + 4.0 * k;  // from the top
        const double yBot = yTop + barH;
        const double H = height * aa;
        glBegin(GL_QUADS);
        for (int i = 0; i < 8; ++i) {
            const SimTK::Vec3 c0 = evaluateColorMap(coloring.map, i / 8.0);
            const SimTK::Vec3 c1 = evaluateColorMap(coloring.map, (i + 1) / 8.0);
            const double ya = yBot - barH * i / 8.0, yb = yBot - barH * (i + 1) / 8.0;
            glColor3d(c0[0], c0[1], c0[2]);
            glVertex2d(x0 * A, H - ya * A);
            glVertex2d(x1 * A, H - ya * A);
            glColor3d(c1[0], c1[1], c1[2]);
            glVertex2d(x1 * A, H - yb * A);
            glVertex2d(x0 * A, H - yb * A);
        }
        glEnd();
        glLineWidth(static_cast<float>(aa));
        glColor3d(0.15, 0.15, 0.17);
        glBegin(GL_LINE_LOOP);
        glVertex2d(x0 * A, H - yBot * A);
        glVertex2d(x1 * A, H - yBot * A);
        glVertex2d(x1 * A, H - yTop * A);
        glVertex2d(x0 * A, H - yTop * A);
        glEnd();
        const SimTK::Vec3 ink(0.1, 0.1, 0.12);
        auto label = [&](double value, double yc) {
            const std::string s = formatNumber(value * coloring.labelScale);
            const auto sz = internal::measureText(s);
            drawText(s, x0 - 3.0 * k - sz.first * k, yc - 0.5 * internal::kGlyphHeight * k, k, ink);
        };
        label(build.scalarMax, yTop);
        label(build.scalarMin, yBot);
        if (build.scalarMin < 0 && build.scalarMax > 0 &&
            std::abs(build.scalarMin + build.scalarMax) <=
                1e-9 * (build.scalarMax - build.scalarMin)) {
            label(0.0, 0.5 * (yTop + yBot));
        }
        if (!coloring.label.empty()) {
            const auto sz = internal::measureText(coloring.label);
            drawText(coloring.label, x1 - sz.first * k, yTop - (sz.second + 4) * k, k, ink);
        }
    }
}

namespace {

// Box filter of AA x AA samples per output pixel, with rows flipped from the
// buffer's bottom-first order; integer arithmetic, so exactly reproducible.
template <int AA>
void downsample(const unsigned char* buffer, int width, int height, std::uint8_t* out,
                std::vector<unsigned>& acc) {
    const int W = width * AA;
    const int H = height * AA;
    constexpr unsigned n = static_cast<unsigned>(AA * AA);
    acc.assign(static_cast<size_t>(width) * 3, 0u);
    for (int y = 0; y < height; ++y) {
        std::fill(acc.begin(), acc.end(), 0u);
        for (int j = 0; j < AA; ++j) {
            const unsigned char* src = buffer + static_cast<size_t>(H - 1 - (y * AA + j)) * W * 4;
            for (int x = 0; x < width; ++x) {
                unsigned* a = &acc[static_cast<size_t>(x) * 3];
                for (int i = 0; i < AA; ++i) {
                    const unsigned char* p = src + (x * AA + i) * 4;
                    a[0] += p[0];
                    a[1] += p[1];
                    a[2] += p[2];
                }
            }
        }
        std::uint8_t* o = out + static_cast<size_t>(y) * width * 3;
        for (size_t k = 0; k < acc.size(); ++k)
            o[k] = static_cast<std::uint8_t>((acc[k] + n / 2) / n);
    }
}

}  // namespace

Image OffscreenRenderer::Impl::readBack() {
    glFinish();  // OSMesa: the buffer is complete only after glFinish
    Image img(width, height);
    std::vector<unsigned> acc;
    switch (aa) {
        case 1:
            downsample<1>(buffer.data(), width, height, img.rgb.data(), acc);
            break;
        case 2:
            downsample<2>(buffer.data(), width, height, img.rgb.data(), acc);
            break;
        case 3:
            downsample<3>(buffer.data(), width, height, img.rgb.data(), acc);
            break;
        default:
            downsample<4>(buffer.data(), width, height, img.rgb.data(), acc);
            break;
    }
    return img;
}

Image OffscreenRenderer::Impl::draw(const SimTK::SimbodyMatterSubsystem* matter,
                                    const SimTK::State* state,
                                    const SimTK::Array_<SimTK::DecorativeGeometry>& geometry,
                                    const std::vector<ShadedSurface>& surfaces,
                                    const SimTK::Transform& X_GB) {
    // 1. Everything to primitives in Ground.
    for (const auto& s : surfaces) s.validate();
    computeScalarRange(surfaces);
    scene.clear();
    {
        internal::SceneBuilder builder(scene, build, warnings, meshCache, matter, state);
        for (const auto& g : geometry) builder.add(g);
    }
    for (const auto& s : surfaces) internal::addSurfaceToScene(s, build, scene);

    // 2. Camera, grid, clip range. The automatic view fits [lo, hi]: this
    // scene's box, or with a growing view the union of every box so far.
    SimTK::Vec3 lo = scene.lo, hi = scene.hi;
    if (autoView == AutomaticView::Growing) {
        if (!scene.isEmpty()) {
            if (frozenValid) {
                for (int k = 0; k < 3; ++k) {
                    lo[k] = std::min(lo[k], grownLo[k]);
                    hi[k] = std::max(hi[k], grownHi[k]);
                }
            }
            grownLo = lo;
            grownHi = hi;
            frozenValid = true;
        } else if (frozenValid) {
            lo = grownLo;
            hi = grownHi;
        }
    }
    CameraView view = camera.resolve(lo, hi, static_cast<double>(width) / height, X_GB);
    if (autoView == AutomaticView::Frozen && frozenValid) {
        if (!camera.followsBody()) {
            view.eye_G = frozenView.eye_G;
            view.target_G = frozenView.target_G;
            view.up_G = frozenView.up_G;
        } else if (camera.getAutoFit()) {
            // Still following the body, at the first frame's distance.
            const SimTK::Vec3 d = view.eye_G - view.target_G;
            view.eye_G =
                view.target_G + (frozenView.eye_G - frozenView.target_G).norm() / d.norm() * d;
        }
    }
    buildGrid(lo, hi);
    if (autoView == AutomaticView::Frozen && !frozenValid) {
        frozenView = view;
        frozenValid = true;
    }
    {
        const SimTK::Vec3 f = view.getForward();
        double zmin = 1e300, zmax = -1e300;
        auto see = [&](const SimTK::Vec3& p) {
            const double z = SimTK::dot(p - view.eye_G, f);
            zmin = std::min(zmin, z);
            zmax = std::max(zmax, z);
        };
        if (!scene.isEmpty()) {
            for (int c = 0; c < 8; ++c) {
                see(SimTK::Vec3((c & 1) ? scene.hi[0] : scene.lo[0],
                                (c & 2) ? scene.hi[1] : scene.lo[1],
                                (c & 4) ? scene.hi[2] : scene.lo[2]));
            }
        }
        for (size_t i = 0; i < gridLines.position.size(); i += 3) {
            see(SimTK::Vec3(gridLines.position[i], gridLines.position[i + 1],
                            gridLines.position[i + 2]));
        }
        if (zmax > zmin) {
            view.far_m = std::max(zmax * 1.02, 1e-3);
            view.near_m = zmin > 0 ? 0.98 * zmin : view.far_m * 1e-3;
            view.near_m = std::max(view.near_m, view.far_m * 2e-4);
        }
    }
    lastView = view;

    // 3. GL.
    makeCurrent();
    glDisable(GL_DITHER);
    glDisable(GL_CULL_FACE);
    glClearColor(static_cast<GLclampf>(bgBottom[0]), static_cast<GLclampf>(bgBottom[1]),
                 static_cast<GLclampf>(bgBottom[2]), 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (bgTop != bgBottom) drawBackground();

    const SimTK::Vec3 f = view.getForward(), r = view.getRight(), u = view.getCameraUp();
    const SimTK::Vec3& e = view.eye_G;
    const double t = std::tan(0.5 * view.verticalFieldOfView_rad);
    const double aspect = static_cast<double>(width) / height;
    const double n = view.near_m, fa = view.far_m;
    const GLdouble proj[16] = {
        1 / (t * aspect),      0, 0, 0, 0, 1 / t, 0, 0, 0, 0, (fa + n) / (n - fa), -1, 0, 0,
        2 * fa * n / (n - fa), 0};
    const GLdouble model[16] = {r[0],
                                u[0],
                                -f[0],
                                0,
                                r[1],
                                u[1],
                                -f[1],
                                0,
                                r[2],
                                u[2],
                                -f[2],
                                0,
                                -SimTK::dot(r, e),
                                -SimTK::dot(u, e),
                                SimTK::dot(f, e),
                                1};
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(proj);
    setUpLights();
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(model);

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);

    // Opaque surfaces, pushed back slightly so that edges drawn on them win.
    glEnable(GL_LIGHTING);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    drawTriangles(scene.opaque);
    glDisable(GL_POLYGON_OFFSET_FILL);

    // Lines and points, unlit, blended (grid fades, transparent edges).
    glDisable(GL_LIGHTING);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    drawLines(scene.lines);
    drawPoints();
    glDepthMask(GL_FALSE);
    drawLines(gridLines);
    glDepthMask(GL_TRUE);

    // Transparent surfaces, back to front.
    glEnable(GL_LIGHTING);
    glEnable(GL_POLYGON_OFFSET_FILL);
    drawTransparent(view);
    glDisable(GL_POLYGON_OFFSET_FILL);

    drawOverlay(view);
    return readBack();
}

// ======================================================= OffscreenRenderer
OffscreenRenderer::OffscreenRenderer(int width_px, int height_px, int antialiasing,
                                     const SimTK::Vec3& background) {
    checkSize(width_px, height_px, antialiasing, "OffscreenRenderer");
    checkColor(background, "OffscreenRenderer");
    impl = std::make_unique<Impl>(width_px, height_px, antialiasing, background);
}

OffscreenRenderer::~OffscreenRenderer() = default;
OffscreenRenderer::OffscreenRenderer(OffscreenRenderer&&) noexcept = default;
OffscreenRenderer& OffscreenRenderer::operator=(OffscreenRenderer&&) noexcept = default;

OffscreenRenderer& OffscreenRenderer::setImageSize(int w, int h) {
    checkSize(w, h, impl->aa, "OffscreenRenderer::setImageSize");
    impl->width = w;
    impl->height = h;
    impl->frozenValid = false;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setAntialiasing(int factor) {
    checkSize(impl->width, impl->height, factor, "OffscreenRenderer::setAntialiasing");
    impl->aa = factor;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setBackground(const SimTK::Vec3& rgb) {
    checkColor(rgb, "OffscreenRenderer::setBackground");
    impl->bgTop = impl->bgBottom = rgb;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setBackgroundGradient(const SimTK::Vec3& top,
                                                            const SimTK::Vec3& bottom) {
    checkColor(top, "OffscreenRenderer::setBackgroundGradient");
    checkColor(bottom, "OffscreenRenderer::setBackgroundGradient");
    impl->bgTop = top;
    impl->bgBottom = bottom;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setAutomaticView(AutomaticView mode) {
    impl->autoView = mode;
    impl->frozenValid = false;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setFreezeAutomaticView(bool freeze) {
    return setAutomaticView(freeze ? AutomaticView::Frozen : AutomaticView::EveryFrame);
}

OffscreenRenderer& OffscreenRenderer::setCamera(const Camera& camera) {
    impl->camera = camera;
    impl->frozenValid = false;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setLighting(const Lighting& l) {
    checkColor(l.keyColor, "OffscreenRenderer::setLighting (keyColor)");
    checkColor(l.fillColor, "OffscreenRenderer::setLighting (fillColor)");
    checkColor(l.ambient, "OffscreenRenderer::setLighting (ambient)");
    if (!(l.specular >= 0 && l.specular <= 1)) {
        throw std::invalid_argument("OffscreenRenderer::setLighting: specular " + fmt(l.specular) +
                                    " is outside the allowed range [0, 1]");
    }
    if (!(l.shininess >= 1 && l.shininess <= 128)) {
        throw std::invalid_argument("OffscreenRenderer::setLighting: shininess " +
                                    fmt(l.shininess) + " is outside the allowed range [1, 128]");
    }
    impl->lighting = l;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setGroundGrid(const GroundGrid& g) {
    if (!(g.spacing_m >= 0) || !std::isfinite(g.spacing_m)) {
        throw std::invalid_argument("OffscreenRenderer::setGroundGrid: spacing " +
                                    fmt(g.spacing_m) +
                                    " m is outside the allowed range [0, inf) (0 = automatic)");
    }
    if (!(g.opacity > 0 && g.opacity <= 1)) {
        throw std::invalid_argument("OffscreenRenderer::setGroundGrid: opacity " + fmt(g.opacity) +
                                    " is outside the allowed range (0, 1]");
    }
    if (!std::isfinite(g.height_m)) {
        throw std::invalid_argument("OffscreenRenderer::setGroundGrid: height must be finite");
    }
    checkColor(g.color, "OffscreenRenderer::setGroundGrid");
    impl->grid = g;
    impl->frozenValid = false;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setScalarColoring(const ScalarColoring& c) {
    if (c.range == ScalarColoring::Range::Fixed &&
        !(c.fixedMin < c.fixedMax && std::isfinite(c.fixedMin) && std::isfinite(c.fixedMax))) {
        throw std::invalid_argument("OffscreenRenderer::setScalarColoring: fixed range [" +
                                    fmt(c.fixedMin) + ", " + fmt(c.fixedMax) +
                                    "] is not allowed (finite, min < max)");
    }
    if (!(c.labelScale != 0) || !std::isfinite(c.labelScale)) {
        throw std::invalid_argument("OffscreenRenderer::setScalarColoring: labelScale " +
                                    fmt(c.labelScale) + " must be finite and non-zero");
    }
    impl->coloring = c;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setDefaultColor(const SimTK::Vec3& rgb) {
    checkColor(rgb, "OffscreenRenderer::setDefaultColor");
    impl->build.defaultColor = rgb;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setShowEdges(bool show) {
    impl->build.showEdges = show;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setCaption(const std::string& text) {
    impl->caption = text;
    return *this;
}

OffscreenRenderer& OffscreenRenderer::setWarningSink(WarningSink sink) {
    impl->warnings.sink = std::move(sink);
    return *this;
}

OffscreenRenderer& OffscreenRenderer::addDecoration(const SimTK::DecorativeGeometry& g) {
    impl->extraDecorations.push_back(g);
    return *this;
}

OffscreenRenderer& OffscreenRenderer::addDecorationGenerator(
    std::shared_ptr<SimTK::DecorationGenerator> generator) {
    if (!generator) {
        throw std::invalid_argument("OffscreenRenderer::addDecorationGenerator: null generator");
    }
    impl->generators.push_back(std::move(generator));
    return *this;
}

OffscreenRenderer& OffscreenRenderer::addSurfaceSource(
    std::shared_ptr<const SurfaceSource> source) {
    if (!source) throw std::invalid_argument("OffscreenRenderer::addSurfaceSource: null source");
    impl->sources.push_back(std::move(source));
    return *this;
}

const Camera& OffscreenRenderer::getCamera() const {
    return impl->camera;
}
const Lighting& OffscreenRenderer::getLighting() const {
    return impl->lighting;
}
const GroundGrid& OffscreenRenderer::getGroundGrid() const {
    return impl->grid;
}
const ScalarColoring& OffscreenRenderer::getScalarColoring() const {
    return impl->coloring;
}
OffscreenRenderer::AutomaticView OffscreenRenderer::getAutomaticView() const {
    return impl->autoView;
}
int OffscreenRenderer::getWidth() const {
    return impl->width;
}
int OffscreenRenderer::getHeight() const {
    return impl->height;
}
int OffscreenRenderer::getAntialiasing() const {
    return impl->aa;
}
int OffscreenRenderer::getNumWarnings() const {
    return impl->warnings.count();
}
const CameraView& OffscreenRenderer::getLastView() const {
    return impl->lastView;
}
SimTK::Vec2 OffscreenRenderer::getLastScalarRange() const {
    return impl->lastRange;
}

Image OffscreenRenderer::render(const SimTK::MultibodySystem& system, const SimTK::State& stateIn) {
    if (!system.systemTopologyHasBeenRealized()) {
        throw std::invalid_argument(
            "OffscreenRenderer::render: the system's topology has not been realized "
            "(call system.realizeTopology() first)");
    }
    const SimTK::State* state = &stateIn;
    SimTK::State copy;
    if (stateIn.getSystemStage() < SimTK::Stage::Position) {
        copy = stateIn;
        system.realize(copy, SimTK::Stage::Position);
        state = &copy;
    }
    SimTK::Array_<SimTK::DecorativeGeometry> geometry;
    for (SimTK::Stage k = SimTK::Stage::Topology; k <= state->getSystemStage(); k = k.next()) {
        system.calcDecorativeGeometryAndAppend(*state, k, geometry);
        if (k == SimTK::Stage::Report) break;
    }
    for (const auto& g : impl->extraDecorations) geometry.push_back(g);
    for (const auto& gen : impl->generators) gen->generateDecorations(*state, geometry);
    std::vector<ShadedSurface> surfaces;
    for (const auto& src : impl->sources) src->appendSurfaces(*state, surfaces);

    const SimTK::SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    SimTK::Transform X_GB;  // the followed body's pose
    if (impl->camera.followsBody()) {
        const SimTK::MobilizedBodyIndex b = impl->camera.getFollowedBody();
        if (b >= matter.getNumBodies()) {
            throw std::invalid_argument("OffscreenRenderer::render: the camera follows body " +
                                        std::to_string(static_cast<int>(b)) +
                                        ", which is not in the system (allowed: 0 to " +
                                        std::to_string(matter.getNumBodies() - 1) + ")");
        }
        X_GB = matter.getMobilizedBody(b).getBodyTransform(*state);
    }
    return impl->draw(&matter, state, geometry, surfaces, X_GB);
}

Image OffscreenRenderer::renderScene(const std::vector<SimTK::DecorativeGeometry>& geometry_G,
                                     const std::vector<ShadedSurface>& surfaces) {
    SimTK::Array_<SimTK::DecorativeGeometry> geometry;
    for (const auto& g : geometry_G) geometry.push_back(g);
    for (const auto& g : impl->extraDecorations) geometry.push_back(g);
    return impl->draw(nullptr, nullptr, geometry, surfaces, SimTK::Transform());
}

void OffscreenRenderer::renderToPng(const SimTK::MultibodySystem& system, const SimTK::State& state,
                                    const std::string& path) {
    render(system, state).writePng(path);
}

}  // namespace flexfold
