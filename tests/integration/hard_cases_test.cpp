// Hard cases that decide whether the visibility maps can be trusted (docs/accuracy.md): vertices
// inside closed meshes and of convex ones, rays exactly through vertices, edges and T-junctions,
// concave creases and corners with the vertex on them, grazing occluders, scenes far from the
// origin, scaled by powers of two, tiny and huge, degenerate triangles, bad frames, resolution
// and memory limits, and the GL near plane. Every case runs through the real plugins in-process
// (the helpers follow tests/integration/vismap_references_test.cpp), on the ray tracer
// ("embree", some cases also "objectlist") and on the OpenGL integrators ("gl":
// opengl_hemicube_visibility, or _global for a global frame), and states the bound it holds the
// result to. Each measured case prints one "[ hard     ]" line: the numbers of docs/accuracy.md.
//
// The boundary-texel bound (as in vismap_references_test.cpp): a texel holds its centre ray's
// value, so |map - closed form| <= the summed weight of the texels an occluder's boundary passes
// through; texels decided wholly inside or outside (their four corner directions on one side,
// beyond an angular margin) must equal the classification.
#include <gtest/gtest.h>

#include "direction_regions.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>

#include "core/geometry/vertex_frames.h"
#include "core/hemicube/hemicube.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/loader.h"
#include "core/runtime/error.h"
#include "core/runtime/memory.h"
#include "core/scene/parser.h"
#include "core/vismap/vismap.h"
#include "core/vismap/vismap_stats.h"
#include "support/references.h"

namespace pbrt {
namespace {

namespace fs = std::filesystem;
using reference::UnoccludedFraction;

constexpr double kPi = 3.14159265358979323846;
// Slack for summing at most 6 * 64^2 weights.
constexpr double kSumSlack = 1e-9;

// ---------------------------------------------------------------------------------------------
// Scene text.

std::string num(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

std::string vec(const Vec3& v) {
    return num(v.x) + " " + num(v.y) + " " + num(v.z);
}

std::string shortNum(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.4g", v);
    return buffer;
}

std::string vecList(const std::vector<Vec3>& vs) {
    std::string s = "[";
    for (const Vec3& v : vs) s += " " + vec(v);
    return s + " ]";
}

std::string sequenceRenderer(const std::vector<Vec3>& positions, const std::vector<Vec3>& views,
                             const std::vector<Vec3>& ups) {
    return "Renderer \"sequence_renderer\" \"point3 positions\" " + vecList(positions) +
           " \"vector3 views\" " + vecList(views) + " \"vector3 ups\" " + vecList(ups) + "\n";
}

// Frames [begin, end) of the vertices of shape `shape` (orientation "auto", "file" or "flip").
std::string meshFrames(int shape, const char* orientation = "auto", int begin = -1, int end = -1) {
    std::string s = "Renderer \"sequence_renderer\" \"integer meshshape\" " +
                    std::to_string(shape) + " \"string orientation\" \"" + orientation + "\"";
    if (begin >= 0)
        s += " \"integer frames\" [ " + std::to_string(begin) + " " + std::to_string(end) + " ]";
    return s + "\n";
}

// A triangle soup as one mesh (float positions are what the renderer stores).
struct Mesh {
    std::vector<Vec3> points;
    std::vector<int> indices;

    int add(const Vec3& p) {
        points.push_back(p);
        return static_cast<int>(points.size()) - 1;
    }
    void triangle(int a, int b, int c) { indices.insert(indices.end(), {a, b, c}); }
    // The triangle wound so that its normal has a positive component along `outside`.
    void oriented(int a, int b, int c, const Vec3& outside) {
        Vec3 n = glm::cross(points[b] - points[a], points[c] - points[a]);
        if (glm::dot(n, outside) < 0) std::swap(b, c);
        triangle(a, b, c);
    }
    std::string shape() const {
        std::string s = "Shape \"trianglemesh\" \"integer indices\" [";
        for (int i : indices) s += " " + std::to_string(i);
        s += " ] \"point P\" [";
        for (const Vec3& p : points) s += " " + vec(p);
        return s + " ]\n";
    }
    // Every vertex moved to the float the renderer stores, so that references use the same
    // geometry.
    Mesh rounded() const {
        Mesh m = *this;
        for (Vec3& p : m.points) p = Vec3(glm::vec3(p));
        return m;
    }
};

// Welds points by their exact coordinates.
struct WeldedMesh : Mesh {
    std::map<std::tuple<double, double, double>, int> index;
    int vertex(const Vec3& p) {
        auto key = std::make_tuple(p.x, p.y, p.z);
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        int i = add(p);
        index[key] = i;
        return i;
    }
};

// Texel-centre face coordinates (2k + 1) / R - 1 for k = 0, step, 2 step, ..., with -1 and +1.
std::vector<double> gridCoordinates(int R, int step) {
    std::vector<double> c = {-1};
    for (int k = 0; k < R; k += step) c.push_back((2.0 * k + 1) / R - 1);
    c.push_back(1);
    return c;
}

// The closed box centre + half * [-1, 1]^3, wound outwards, each face a grid over `coords`
// (face coordinates a, b of cubeFaceBasis: point = forward + a sAxis + b tAxis), vertices
// welded. With the texel-centre coordinates of gridCoordinates and an eye at the centre with
// axis-aligned frames, the texel-centre rays pass exactly through the grid's vertices, the
// midpoints of its edges and the centres of its cells (on the cell diagonals).
WeldedMesh gridBox(const std::vector<double>& coords, const Vec3& centre = Vec3(0.0),
                   double half = 1) {
    WeldedMesh m;
    const int n = static_cast<int>(coords.size());
    for (CubeFace face : kAllCubeFaces) {
        const CubeFaceBasis b = cubeFaceBasis(face);
        auto at = [&](int i, int j) {
            return m.vertex(centre +
                            half * (b.forward + coords[i] * b.sAxis + coords[j] * b.tAxis));
        };
        for (int j = 0; j + 1 < n; ++j)
            for (int i = 0; i + 1 < n; ++i) {
                int p00 = at(i, j), p10 = at(i + 1, j), p01 = at(i, j + 1), p11 = at(i + 1, j + 1);
                m.oriented(p00, p10, p11, b.forward);
                m.oriented(p00, p11, p01, b.forward);
            }
    }
    return m;
}

// ---------------------------------------------------------------------------------------------
// Rendering in-process.

std::string freshDirectory(std::string name) {
    static int counter = 0;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    fs::path dir = fs::path(::testing::TempDir()) / ("pbrt_hard_" + std::to_string(getpid()) + "_" +
                                                     name + "_" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

struct Outcome {
    std::vector<std::string> files;
    std::vector<std::string> warnings;
    std::vector<std::pair<int64_t, std::string>> failedFrames;
    std::string error;  // what() of the exception that stopped loading or rendering, else ""
    std::vector<Vismap> maps() const {
        std::vector<Vismap> m;
        for (const std::string& f : files) m.push_back(readVismapFile(f));
        return m;
    }
};

// Parses `text` (every "@OUT@" becomes <dir>/map.vismap), lets `edit` change the description
// (to put values the scene language cannot write, such as NaN, into parameters), loads and
// renders it. Exceptions are caught into Outcome::error.
Outcome run(std::string text, const std::string& dir,
            const std::function<void(SceneDescription&)>& edit = nullptr) {
    const std::string out = dir + "/map.vismap";
    for (size_t at = text.find("@OUT@"); at != std::string::npos; at = text.find("@OUT@", at))
        text.replace(at, 5, out);
    Outcome o;
    Diagnostics diag([](const std::string&) {});
    try {
        SceneDescription description = parseSceneString(text, "hard_cases_test.pbrt", diag,
                                                        std::string(PBRT_SOURCE_DIR) + "/scenes");
        if (edit) edit(description);
        PluginRegistry registry;
        LoadedScene loaded = loadScene(description, registry, diag);
        RenderJob job{*loaded.scene,
                      *loaded.sampler,
                      *loaded.camera,
                      *loaded.integrator,
                      *loaded.film,
                      loaded.cameraToWorld,
                      {},
                      diag,
                      {}};
        job.options.quiet = true;
        loaded.renderer->render(job);
        o.files = job.filesWritten;
        o.failedFrames = job.failedFrames;
    } catch (const std::exception& e) {
        o.error = e.what();
    }
    o.warnings = diag.warnings();
    return o;
}

// Only loads (creates every plugin); "" or the error.
std::string loadOnly(const std::string& text) {
    Diagnostics diag([](const std::string&) {});
    try {
        SceneDescription description = parseSceneString(text, "hard_cases_test.pbrt", diag,
                                                        std::string(PBRT_SOURCE_DIR) + "/scenes");
        PluginRegistry registry;
        LoadedScene loaded = loadScene(description, registry, diag);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += l + "\n";
    return s;
}

// A hemicube scene on back end `backend` ("embree", "objectlist", or "gl" for the OpenGL
// integrator that matches the camera); `preamble` (LookAt, Renderer) comes before the Camera.
std::string hemicubeScene(const std::string& backend, bool local, int R,
                          const std::string& preamble, const std::string& world,
                          const std::string& glParams = "") {
    const bool gl = backend == "gl";
    const std::string r = std::to_string(R);
    const std::string integrator =
        !gl ? "\"visibility\""
            : std::string(local ? "\"opengl_hemicube_visibility\""
                                : "\"opengl_hemicube_visibility_global\"") +
                  " " + glParams;
    return preamble + "Camera \"" + (local ? "hemicube_camera" : "hemicube_camera_global") +
           "\"\nFilm \"hemicube_vismap\" \"string filename\" \"@OUT@\" \"integer xresolution\" " +
           r + " \"integer yresolution\" " + r + "\nSampler \"hemicube_sampler\"\n" +
           "SurfaceIntegrator " + integrator + "\nAccelerator \"" +
           (gl ? std::string("objectlist") : backend) + "\"\nWorldBegin\n" + world + "WorldEnd\n";
}

// Renders and expects success with no failed frame.
std::vector<Vismap> renderMaps(const std::string& text, const std::string& name,
                               std::vector<std::string>* warnings = nullptr) {
    std::string dir = freshDirectory(name);
    Outcome o = run(text, dir);
    EXPECT_EQ(o.error, "");
    EXPECT_TRUE(o.failedFrames.empty()) << o.failedFrames.size() << " frames failed";
    if (warnings)
        *warnings = o.warnings;
    else
        EXPECT_TRUE(o.warnings.empty()) << joined(o.warnings);
    std::vector<Vismap> maps = o.maps();
    fs::remove_all(dir);
    return maps;
}

// The frame a map was rendered in, from its header.
HemicubeFrame frameOf(const Vismap& map) {
    std::optional<HemicubeFrame> f =
        map.header.frameType == VismapFrameType::Local
            ? HemicubeFrame::fromView(map.header.position, map.header.view, map.header.up)
            : HemicubeFrame::global(map.header.position);
    EXPECT_TRUE(f.has_value());
    return f.value_or(HemicubeFrame{});
}

bool finiteVec(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Texels (computed ones: above the horizon of a local map) that differ from `value`.
int64_t texelsNot(const Vismap& map, int value) {
    const int R = static_cast<int>(map.header.width);
    const bool local = map.header.frameType == VismapFrameType::Local;
    int64_t wrong = 0;
    for (int f = 0; f < static_cast<int>(map.faces.size()); ++f)
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const CubeFace face = *cubeFaceFromIndex(f);
                const int want = (!local || aboveHorizon(face, i, j, R)) ? value : 0;
                wrong += map.at(f, i, j) != want;
            }
    return wrong;
}

int64_t texelsDiffering(const Vismap& a, const Vismap& b) {
    int64_t d = 0;
    if (a.faces.size() != b.faces.size()) return -1;
    for (size_t f = 0; f < a.faces.size(); ++f) {
        if (a.faces[f].size() != b.faces[f].size()) return -1;
        for (size_t t = 0; t < a.faces[f].size(); ++t) d += a.faces[f][t] != b.faces[f][t];
    }
    return d;
}

void report(const std::string& backend, const std::string& what) {
    std::printf("[ hard     ] %-10s %s\n", backend.c_str(), what.c_str());
}

using testing::angleBetween;
using testing::Cover;
using testing::Occluder;
using testing::texelCorners;

using testing::Evaluation;

// A local map against an occluder, in the frame its header records.
Evaluation evaluate(const Vismap& map, const Occluder& occluder,
                    const UnoccludedFraction& expected) {
    return testing::evaluate(map, frameOf(map), occluder, expected);
}

using testing::expectWithinBound;

// ---------------------------------------------------------------------------------------------
// An independent reference for triangle soups, texel by texel.
//
// The ray from o along d passes through triangle (a, b, c) when d lies in the cone the triangle
// spans from o: the signs of d . ((p - o) x (q - o)) over its three edges (p, q) all equal the
// sign of the triple product (a - o) . ((b - o) x (c - o)). A triangle whose plane contains o
// (zero triple product, including every zero-area or collinear triangle) blocks nothing.
// `margin` is the smallest angular distance of d from the planes through o and an edge (the
// great circles the triangle's outline lies on, seen from o): a ray tracer's edge tests and a
// rasterizer's edge functions are decided robustly when it exceeds their rounding.
struct SoupTest {
    bool hit = false;
    double angular = std::numeric_limits<double>::infinity();   // radians
    double relative = std::numeric_limits<double>::infinity();  // of the edge test's terms
};

SoupTest soupTest(const Mesh& mesh, const Vec3& o, const Vec3& d) {
    SoupTest r;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const Vec3 p[3] = {mesh.points[mesh.indices[t]] - o, mesh.points[mesh.indices[t + 1]] - o,
                           mesh.points[mesh.indices[t + 2]] - o};
        const double volume = glm::dot(p[0], glm::cross(p[1], p[2]));
        if (volume == 0) continue;
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
            const Vec3 n = glm::cross(p[k], p[(k + 1) % 3]);
            const double s = glm::dot(d, n);
            if (s * volume <= 0) inside = false;
            r.angular = std::min(r.angular, std::abs(s) / (glm::length(n) * glm::length(d)));
            r.relative = std::min(
                r.relative,
                std::abs(s) / (glm::length(p[k]) * glm::length(p[(k + 1) % 3]) * glm::length(d)));
        }
        r.hit = r.hit || inside;
    }
    return r;
}

// The float ray the hemicube camera traces for texel (i, j) of an axis-aligned local frame at a
// float origin (identity rotation: the direction is exactly the normalized cube-face direction).
Vec3 floatTexelDirection(CubeFace face, int i, int j, int R) {
    return Vec3(glm::vec3(glm::normalize(texelCenterDirection(face, i, j, R))));
}

struct SoupCheck {
    int64_t checked = 0, skipped = 0, blocked = 0, wrong = 0;
    std::string firstWrong;
};

// How close to an edge a decision may be and still be checked. Ray tracers decide the signs
// of the edge tests in float: the edge test's value relative to its terms must exceed 1e-6 (16
// float ulps). The rasterizer snaps vertices to 1/256 of a pixel (llvmpipe), a pixel spanning
// 2 / R of the face plane: the angular distance from the outline must exceed 1/64 of a pixel,
// and the float condition too.
struct DecisionMargin {
    double angular = 0, relative = 1e-6;
};
DecisionMargin decisionMargin(const std::string& backend, int R) {
    return backend == "gl" ? DecisionMargin{2.0 / R / 64, 1e-6} : DecisionMargin{0, 1e-6};
}

// Every computed texel of a local map rendered at `origin` with view +z and up +y against
// soupTest; texels closer to an edge than `margin` are skipped.
SoupCheck checkSoup(const Vismap& map, const Mesh& mesh, const Vec3& origin,
                    const DecisionMargin& margin) {
    const int R = static_cast<int>(map.header.width);
    SoupCheck c;
    for (int f = 0; f < kLocalFaceCount; ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        const TexelRange range = localTexelRange(face, R);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                SoupTest t = soupTest(mesh, origin, floatTexelDirection(face, i, j, R));
                if (t.angular < margin.angular || t.relative < margin.relative) {
                    ++c.skipped;
                    continue;
                }
                ++c.checked;
                c.blocked += t.hit;
                const int want = t.hit ? 0 : 1;
                if (map.at(f, i, j) != want && c.wrong++ == 0)
                    c.firstWrong = std::string(cubeFaceName(face)) + " (" + std::to_string(i) +
                                   ", " + std::to_string(j) + ") is " +
                                   std::to_string(map.at(f, i, j));
            }
    }
    return c;
}

// The back end is the parameter.
class HardCase : public ::testing::TestWithParam<const char*> {
  protected:
    std::string backend() const { return GetParam(); }
    bool gl() const { return backend() == "gl"; }
};
class HardCaseClosure : public HardCase {};
class HardCaseCrease : public HardCase {};
class HardCaseGrazing : public HardCase {};
class HardCaseFarFromOrigin : public HardCase {};
class HardCaseScale : public HardCase {};
class HardCaseDegenerate : public HardCase {};
class HardCaseBadFrame : public HardCase {};

// ---------------------------------------------------------------------------------------------
// 1. Closures: exactly 0 inside a closed mesh, exactly 1 at a vertex of a convex one.

// From the centre of a closed box whose faces are grids on the texel-centre coordinates (every
// other one), every texel-centre ray of an axis-aligned frame passes exactly through a vertex,
// an edge midpoint or a cell diagonal of the box's triangles. Bound: exact, every texel 0, in
// local frames looking along +z, -x and +y, a generic local frame and a global frame.
TEST_P(HardCaseClosure, InsideBoxRaysThroughVerticesAndEdges) {
    const int R = 16;
    const std::vector<double> coords = gridCoordinates(R, 2);
    const WeldedMesh box = gridBox(coords);
    // How the rays of the +Z face meet the grid (the other faces alike, up to a permutation).
    int throughVertex = 0, throughEdge = 0, throughDiagonal = 0;
    auto onGrid = [&](double c) {
        return std::find(coords.begin(), coords.end(), c) != coords.end();
    };
    for (int j = 0; j < R; ++j)
        for (int i = 0; i < R; ++i) {
            const bool a = onGrid((2.0 * i + 1) / R - 1), b = onGrid((2.0 * j + 1) / R - 1);
            (a && b ? throughVertex : a || b ? throughEdge : throughDiagonal) += 1;
        }
    const std::vector<Vec3> views = {{0, 0, 1}, {-1, 0, 0}, {0, 1, 0}, {0.3, -0.4, 0.8}};
    const std::vector<Vec3> ups = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, 1}};
    for (bool local : {true, false}) {
        const std::vector<Vec3> positions(local ? views.size() : 1, Vec3(0.0));
        const std::vector<Vec3> v(views.begin(), views.begin() + positions.size());
        const std::vector<Vec3> u(ups.begin(), ups.begin() + positions.size());
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), local, R, sequenceRenderer(positions, v, u), box.shape()),
            "insidegrid");
        ASSERT_EQ(maps.size(), positions.size());
        for (const Vismap& m : maps) {
            EXPECT_EQ(texelsNot(m, 0), 0)
                << (local ? "local" : "global") << " frame " << m.header.frameIndex;
            EXPECT_EQ(visibleFractions(m).cosineWeighted, 0.0);
        }
    }
    EXPECT_GT(throughVertex, 0);
    EXPECT_GT(throughEdge, 0);
    EXPECT_GT(throughDiagonal, 0);
    report(backend(), "inside grid box R=16: every texel 0 (local x4, global); +Z rays through " +
                          std::to_string(throughVertex) + " vertices, " +
                          std::to_string(throughEdge) + " edges, " +
                          std::to_string(throughDiagonal) + " cell diagonals");
}

// At every vertex of closed meshes, the normal pointing inwards ("flip": the frame is 2^-20 of
// the scene's extent inside): every texel 0 (exact). Pointing outwards ("auto") at every vertex
// of the convex meshes: every texel above the horizon 1 (exact). Meshes: the welded grid box
// (flat vertices, edges and corners), a thin slab (box 1 x 1 x 2^-8: at its corners the normal
// is 0.008 rad from the big faces' normal, and the offset's component off the side faces is
// below half a float spacing, so the frame would round onto the side faces' planes; see
// offsetOffFloat in core/geometry/surface_offset.h) and a tetrahedron (sharp corners whose normal
// cones are narrow).
struct Solid {
    const char* name;
    Mesh mesh;
};

// The closed convex meshes of the closure cases, wound outwards.
std::vector<Solid> convexSolids() {
    std::vector<Solid> solids;
    solids.push_back({"grid box", gridBox(gridCoordinates(4, 1))});
    solids.push_back({"slab", gridBox({-1, 1}, Vec3(0.0), 1.0)});
    for (Vec3& p : solids.back().mesh.points) p *= Vec3(0.5, 0.5, 1.0 / 512);
    Mesh tet;
    for (const Vec3& p :
         {Vec3(0.1, 0.2, 0.05), Vec3(3, 0.3, -0.2), Vec3(0.4, 2.5, 0.1), Vec3(0.7, 0.9, 1.75)})
        tet.add(p);
    const Vec3 centroid = (tet.points[0] + tet.points[1] + tet.points[2] + tet.points[3]) / 4.0;
    for (std::array<int, 3> f : {std::array<int, 3>{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}})
        tet.oriented(f[0], f[1], f[2],
                     (tet.points[f[0]] + tet.points[f[1]] + tet.points[f[2]]) / 3.0 - centroid);
    solids.push_back({"tetrahedron", tet});
    return solids;
}

TEST_P(HardCaseClosure, VerticesOfClosedAndConvexMeshes) {
    const std::vector<Solid> solids = convexSolids();
    for (const Solid& s : solids) {
        SCOPED_TRACE(s.name);
        for (const char* orientation : {"auto", "flip"}) {
            const int want = std::string(orientation) == "auto" ? 1 : 0;
            std::vector<Vismap> maps = renderMaps(
                hemicubeScene(backend(), true, 16, meshFrames(0, orientation), s.mesh.shape()),
                "closure");
            ASSERT_EQ(maps.size(), s.mesh.points.size());
            int64_t wrong = 0;
            for (const Vismap& m : maps) wrong += texelsNot(m, want);
            EXPECT_EQ(wrong, 0) << orientation;
            report(backend(), std::string(s.name) + " " + orientation + ": " +
                                  std::to_string(maps.size()) + " vertices, texels != " +
                                  std::to_string(want) + ": " + std::to_string(wrong));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Concave creases and corners, the vertex on them.

// The V-groove of opening angle b as one mesh whose vertex 0 is the midpoint of the crease (on
// the y axis, walls of extent L), so that its frame (meshshape, frame 0) sits 2^-20 L above the
// crease along the area-weighted normal, the bisector (+z).
Mesh vGrooveMesh(double degrees, double L, const Vec3& offset = Vec3(0.0)) {
    const double b = degrees * kPi / 180, s = std::sin(b / 2), c = std::cos(b / 2);
    Mesh m;
    const Vec3 crease[3] = {{0, 0, 0}, {0, -L, 0}, {0, L, 0}};
    for (const Vec3& p : crease) m.add(offset + p);
    for (int side : {1, -1}) {
        const Vec3 w(side * s, 0, c), inward(-side * c, 0, s);
        int base = static_cast<int>(m.points.size());
        for (const Vec3& p : crease) m.add(offset + p + L * w);
        // (crease 1, 0, wall 0, wall 1) and (crease 0, 2, wall 2, wall 0): three triangles at
        // vertex 0 on either wall.
        m.oriented(1, 0, base + 0, inward);
        m.oriented(1, base + 0, base + 1, inward);
        m.oriented(0, 2, base + 2, inward);
        m.oriented(0, base + 2, base + 0, inward);
    }
    return m;
}

// Three quads [0, L]^2 on the coordinate planes through `corner`, vertex 0 the corner: the
// normal there is (1, 1, 1) / sqrt(3).
Mesh cubeCornerMesh(double L, const Vec3& corner = Vec3(0.0)) {
    Mesh m;
    int o = m.add(corner);
    const Vec3 axes[3] = {{L, 0, 0}, {0, L, 0}, {0, 0, L}};
    int a[3];
    for (int k = 0; k < 3; ++k) a[k] = m.add(corner + axes[k]);
    for (int k = 0; k < 3; ++k) {
        const int u = a[(k + 1) % 3], v = a[(k + 2) % 3];
        int uv = m.add(corner + axes[(k + 1) % 3] + axes[(k + 2) % 3]);
        Vec3 inward(0.0);
        inward[k] = 1;
        m.oriented(o, u, uv, inward);
        m.oriented(o, uv, v, inward);
    }
    return m;
}

Occluder vGrooveOccluder(double degrees, double margin) {
    const double b = degrees * kPi / 180, s = std::sin(b / 2), c = std::cos(b / 2);
    return Occluder::makeRegion({{-c, 0, s}, {c, 0, s}}, /*blocked=*/false, margin);
}

Occluder cubeCornerOccluder(double margin) {
    return Occluder::makeRegion({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, /*blocked=*/false, margin);
}

// The angular margin for walls of extent L seen from a frame at `eye` near the crease point
// `apex`: directions within (eye distance + rounding) / L of a wall's plane may escape past its
// finite edge; 4x that, and never below 1e-6.
double finiteWallMargin(const Vismap& map, const Vec3& apex, double L) {
    const double ulp =
        std::max({std::abs(apex.x), std::abs(apex.y), std::abs(apex.z), L}) * std::ldexp(1.0, -23);
    return std::max(1e-6, 4 * (glm::length(map.header.position - apex) + ulp) / L);
}

// V-grooves of opening angles 10 to 178 degrees, the vertex on the crease (orientation "auto":
// the groove is an open surface and keeps its winding, though its volume about its centroid is
// clearly negative), R = 32. Bound: the boundary-texel bound on both fractions against sin(b/2)
// and b/pi; every decided texel right (ray tracers), at most 1% wrong (GL).
TEST_P(HardCaseCrease, VGrooveVertexOnTheCrease) {
    const double L = 4096;
    for (double degrees : {10.0, 30.0, 60.0, 90.0, 120.0, 150.0, 170.0, 178.0}) {
        SCOPED_TRACE(shortNum(degrees) + " degrees");
        const Mesh groove = vGrooveMesh(degrees, L);
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), true, 32, meshFrames(0, "auto", 0, 1), groove.shape()),
            "vgroove");
        ASSERT_EQ(maps.size(), 1u);
        EXPECT_NEAR(glm::length(maps[0].header.view - Vec3(0, 0, 1)), 0, 1e-15);
        const double margin = finiteWallMargin(maps[0], Vec3(0.0), L);
        Evaluation e = evaluate(maps[0], vGrooveOccluder(degrees, margin),
                                reference::vGroove(degrees * kPi / 180));
        report(backend(), e.line("vgroove on crease " + shortNum(degrees) + "deg R=32"));
        expectWithinBound(backend(), e);
    }
}

// The inside cube corner, the vertex on the corner (frame along (1, 1, 1)), R = 16, 32, 64.
// Bound: the boundary-texel bound against sqrt(3)/4 and 1/4; decided texels as above.
TEST_P(HardCaseCrease, InsideCubeCornerVertexOnTheCorner) {
    const double L = 4096;
    const Mesh corner = cubeCornerMesh(L);
    for (int R : {16, 32, 64}) {
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), true, R, meshFrames(0, "auto", 0, 1), corner.shape()),
            "corner");
        ASSERT_EQ(maps.size(), 1u);
        const double margin = finiteWallMargin(maps[0], Vec3(0.0), L);
        Evaluation e = evaluate(maps[0], cubeCornerOccluder(margin), reference::insideCubeCorner());
        report(backend(), e.line("cube corner on corner R=" + std::to_string(R)));
        expectWithinBound(backend(), e);
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Grazing occluders a hair above the tangent plane.

// The vertex at the centre of a flat ground [-L, L]^2 (L = 4096, so its frame is 2^-8 above the
// ground) under a disk of radius 1024: at height 2^-7 (2^-8 above the eye: it blocks all but a
// sliver of 3.8e-6 rad above the horizon) the computed texels are all 0; at height 2^-9 (below
// the eye) all 1; both exact, and within the boundary-texel bound of the coaxial-disk closed
// form. A wall of height 2^-6 at distance 64 (1.8e-4 rad above the eye's horizon, within the
// first texel row): all 1, exact.
TEST_P(HardCaseGrazing, OccludersAHairAboveTheTangentPlane) {
    const double L = 4096, radius = 1024;
    Mesh ground;
    ground.add({0, 0, 0});
    for (const Vec3& p : {Vec3(-L, -L, 0), Vec3(L, -L, 0), Vec3(L, L, 0), Vec3(-L, L, 0)})
        ground.add(p);
    for (int k = 0; k < 4; ++k) ground.oriented(0, 1 + k, 1 + (k + 1) % 4, {0, 0, 1});
    struct Case {
        const char* name;
        std::string occluder;
        double diskHeight;  // > 0: a disk at this height; 0: the wall
        int want;
    };
    const double d = 64, h = std::ldexp(1.0, -6);
    const Case cases[] = {
        {"disk 2^-8 above the eye", "", std::ldexp(1.0, -7), 0},
        {"disk 2^-9 below the eye", "", std::ldexp(1.0, -9), 1},
        {"wall 1.8e-4 rad above the horizon",
         Mesh{{{d, -L, 0}, {d, L, 0}, {d, L, h}, {d, -L, h}}, {0, 1, 2, 0, 2, 3}}.shape(), 0, 1}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        std::string world = ground.shape() + c.occluder;
        if (c.diskHeight > 0)
            world += "Shape \"disk\" \"float height\" " + num(c.diskHeight) + " \"float radius\" " +
                     num(radius) + "\n";
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), true, 32, meshFrames(0, "auto", 0, 1), world), "grazing");
        ASSERT_EQ(maps.size(), 1u);
        const double eye = maps[0].header.position.z;
        EXPECT_EQ(eye, std::ldexp(1.0, -8));
        EXPECT_EQ(texelsNot(maps[0], c.want), 0);
        if (c.diskHeight > 0) {
            const double above = c.diskHeight - eye;
            const UnoccludedFraction expected =
                above > 0 ? reference::coaxialDisk(radius, above) : UnoccludedFraction{1, 1};
            const Occluder occluder =
                Occluder::makeCap({0, 0, 1}, above > 0 ? std::atan2(radius, above) : 0, 1e-6);
            Evaluation e = evaluate(maps[0], occluder, expected);
            report(backend(), e.line(c.name));
            expectWithinBound(backend(), e);
        } else {
            const double above = h - eye;
            Evaluation e =
                evaluate(maps[0], Occluder::makeRegion({{1, 0, 0}, {above / d, 0, -1}}, true, 1e-6),
                         reference::lowWall(d, above));
            report(backend(), e.line(c.name));
            expectWithinBound(backend(), e);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Far from the origin.

// The cube corner and the 90-degree V-groove translated by T = 1e5, 1e6, 1e7 and 1e9 along
// (1, -1/2, 1/4), with walls of extent L = 2^k ~ T / 3 and (small features far out) ~ T / 1024,
// exact floats, the vertex on the corner or crease: within the boundary-texel bound of the
// closed form, decided texels as in section 2 (the margin grows with the frame's offset 2^-20 *
// extent and the float spacing at T, both relative to L: up to 4e-3 rad for T / 1024).
TEST_P(HardCaseFarFromOrigin, CornerAndGrooveTranslated) {
    for (double T : {1e5, 1e6, 1e7, 1e9})
        for (double ratio : {1.0 / 3, 1.0 / 1024}) {
            const double L = std::ldexp(1.0, static_cast<int>(std::floor(std::log2(T * ratio))));
            const Vec3 at(T, -T / 2, T / 4);
            const std::string where = " at T=" + shortNum(T) + " L=" + shortNum(L);
            SCOPED_TRACE(where);
            for (int groove = 0; groove < 2; ++groove) {
                const Mesh mesh = groove ? vGrooveMesh(90, L, at) : cubeCornerMesh(L, at);
                std::vector<Vismap> maps = renderMaps(
                    hemicubeScene(backend(), true, 32, meshFrames(0, "auto", 0, 1), mesh.shape()),
                    "far");
                ASSERT_EQ(maps.size(), 1u);
                const double margin = finiteWallMargin(maps[0], at, L);
                Evaluation e = groove ? evaluate(maps[0], vGrooveOccluder(90, margin),
                                                 reference::vGroove(kPi / 2))
                                      : evaluate(maps[0], cubeCornerOccluder(margin),
                                                 reference::insideCubeCorner());
                report(backend(), e.line((groove ? "vgroove 90deg" : "cube corner") + where));
                expectWithinBound(backend(), e);
            }
        }
}

// The grid box of section 1 translated by T and scaled by 2^(ceil(log2 T) - 10) (so every
// coordinate is an exact float): from its centre every texel is 0; at its vertices, inwards
// every texel is 0 and outwards every texel above the horizon is 1 (all exact).
TEST_P(HardCaseFarFromOrigin, ClosedAndConvexTranslated) {
    const int R = 16;
    for (double T : {1e5, 1e6, 1e7}) {
        SCOPED_TRACE("T " + num(T));
        const double half = std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(T))) - 10);
        const Vec3 centre(T, -T, T);
        const WeldedMesh fine = gridBox(gridCoordinates(R, 2), centre, half);
        std::vector<Vismap> inside = renderMaps(
            hemicubeScene(backend(), true, R,
                          sequenceRenderer({centre, centre}, {{0, 0, 1}, {0.3, -0.4, 0.8}},
                                           {{0, 1, 0}, {0, 0, 1}}),
                          fine.shape()),
            "farinside");
        ASSERT_EQ(inside.size(), 2u);
        int64_t centre0 = 0;
        for (const Vismap& m : inside) centre0 += texelsNot(m, 0);
        EXPECT_EQ(centre0, 0);
        const WeldedMesh coarse = gridBox(gridCoordinates(4, 1), centre, half);
        int64_t wrong[2] = {0, 0};
        for (int flip = 0; flip < 2; ++flip) {
            std::vector<Vismap> maps =
                renderMaps(hemicubeScene(backend(), true, R, meshFrames(0, flip ? "flip" : "auto"),
                                         coarse.shape()),
                           "farvertices");
            ASSERT_EQ(maps.size(), coarse.points.size());
            for (const Vismap& m : maps) wrong[flip] += texelsNot(m, flip ? 0 : 1);
            EXPECT_EQ(wrong[flip], 0) << (flip ? "inwards" : "outwards");
        }
        report(backend(), "grid box at T=" + shortNum(T) + " half " + shortNum(half) +
                              ": centre, texels != 0: " + std::to_string(centre0) +
                              "; vertices outwards, != 1: " + std::to_string(wrong[0]) +
                              "; inwards, != 0: " + std::to_string(wrong[1]));
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Scaled by powers of two; tiny and huge scenes.

// The V-groove of 60 degrees with its crease vertices as frames, a cube corner, a sphere and a
// scalene triangle, all multiplied by 2^k.
std::string scaledClutter(double scale) {
    Mesh groove = vGrooveMesh(60, 4);
    for (Vec3& p : groove.points) p *= scale;
    Mesh corner = cubeCornerMesh(2, Vec3(-3, 0.5, 0.25));
    for (Vec3& p : corner.points) p *= scale;
    Mesh tri{{Vec3(2, -0.3, 0.5) * scale, Vec3(2.5, 0.9, 1.5) * scale, Vec3(1.2, 0.2, 2.6) * scale},
             {0, 1, 2}};
    return groove.shape() + corner.shape() + tri.shape() + "AttributeBegin Translate " +
           vec(Vec3(-0.75, -1.5, 2.5) * scale) + " Shape \"sphere\" \"float radius\" " +
           num(0.625 * scale) + " AttributeEnd\n";
}

// k = -100 ... 120: extents from 3e-30 to 1e37, the frames' offsets (2^-20 of the extent) still
// normal floats. The float ray/triangle tests multiply three coordinates and would under- or
// overflow beyond about 2^+-42 (they did: thousands of texels wrong at 2^+-60) but for the
// accelerators' normalization (normalizingScale, core/geometry/mesh.h). Bound: every texel of every
// frame equals the unscaled run's (bit-identical) and every header position is exactly scaled,
// ray tracers and GL alike.
TEST_P(HardCaseScale, PowersOfTwoGiveIdenticalMaps) {
    const int R = 32;
    std::vector<Vismap> base = renderMaps(
        hemicubeScene(backend(), true, R, meshFrames(0, "auto", 0, 3), scaledClutter(1)), "s1");
    ASSERT_EQ(base.size(), 3u);
    int64_t zeros = 0;
    for (const Vismap& m : base) zeros += localTexelCount(R) - texelsNot(m, 0);
    EXPECT_GT(zeros, R * R);  // the walls and clutter are seen
    std::string measured;
    for (int k : {-100, -60, -30, -10, -1, 1, 10, 30, 60, 90, 100, 120}) {
        SCOPED_TRACE("2^" + std::to_string(k));
        const double scale = std::ldexp(1.0, k);
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), true, R, meshFrames(0, "auto", 0, 3), scaledClutter(scale)),
            "scaled");
        ASSERT_EQ(maps.size(), base.size());
        int64_t differing = 0;
        for (size_t f = 0; f < maps.size(); ++f) {
            differing += texelsDiffering(maps[f], base[f]);
            EXPECT_EQ(maps[f].header.position, base[f].header.position * scale);
        }
        EXPECT_EQ(differing, 0);
        measured += " 2^" + std::to_string(k) + ":" + std::to_string(differing);
    }
    report(backend(), "powers of two, texels differing from scale 1:" + measured);
}

// Beyond the end of the rays: the rays' finite "infinity" (Ray::tMax and the visibility
// integrator's maxdistance default, 1e30) means no end, so a scene larger than 1e30 (2^100 ~
// 1.3e30: its walls lie beyond 1e30 from the vertex) is seen whole. Bound: bit-identical to
// scale 1.
TEST_P(HardCaseScale, BeyondTheRaysEnd) {
    const int R = 16;
    std::vector<Vismap> base = renderMaps(
        hemicubeScene(backend(), true, R, meshFrames(0, "auto", 0, 1), scaledClutter(1)), "s1");
    std::vector<Vismap> huge =
        renderMaps(hemicubeScene(backend(), true, R, meshFrames(0, "auto", 0, 1),
                                 scaledClutter(std::ldexp(1.0, 100))),
                   "huge");
    ASSERT_EQ(base.size(), 1u);
    ASSERT_EQ(huge.size(), 1u);
    const int64_t d = texelsDiffering(huge[0], base[0]);
    EXPECT_EQ(d, 0);
    report(backend(),
           "scale 2^100 (beyond 1e30): texels differing from scale 1: " + std::to_string(d));
}

// ---------------------------------------------------------------------------------------------
// 6. Degenerate input.

// A frame at the origin looking along +z, R = 32, over a tilted quad and a scalene triangle.
constexpr int kSoupR = 32;
Mesh baseOccluders() {
    Mesh m;
    for (const Vec3& p :
         {Vec3(-1, -0.25, 2), Vec3(0.5, -0.5, 2.5), Vec3(0.75, 1, 2.25), Vec3(-1.25, 0.75, 1.75)})
        m.add(p);
    m.triangle(0, 1, 2);
    m.triangle(0, 2, 3);
    int a = m.add({2, -1, 0.3}), b = m.add({2, 1.2, 0.8}), c = m.add({2, 0.1, 1.6});
    m.triangle(a, b, c);
    return m;
}

Mesh joinedMeshes(const Mesh& a, const Mesh& b) {
    Mesh m = a;
    const int base = static_cast<int>(m.points.size());
    m.points.insert(m.points.end(), b.points.begin(), b.points.end());
    for (int i : b.indices) m.indices.push_back(base + i);
    return m;
}

const std::string kSoupFrame = "LookAt 0 0 0  0 0 1  0 1 0\n";

// Zero-area triangles (three equal vertices; two equal; two that are equal once rounded to
// float) and collinear ones, placed exactly on texel-centre rays: one along row 9 of +Z, whose
// every texel-centre ray passes through it, one along column 5 of +X. Bound: the map is
// bit-identical to the map without them (they block nothing), every backend; and every texel
// decided by the independent test (which skips no degenerate triangle: they have no volume
// with the eye) is right. A mesh of degenerate triangles alone gives its vertices no normal:
// no frame, one warning, no failed frame, no NaN, and an error: nothing can be rendered.
TEST_P(HardCaseDegenerate, ZeroAreaAndCollinearTrianglesBlockNothing) {
    const int R = kSoupR;
    auto onRay = [R](CubeFace f, int i, int j, double t) {
        return t * texelCenterDirection(f, i, j, R);
    };
    Mesh degenerate;
    for (std::array<int, 3> r :
         {std::array<int, 3>{4, 3, 7}, {4, 20, 25}, {0, 6, 12}, {2, 9, 27}}) {
        const CubeFace f = *cubeFaceFromIndex(r[0]);
        int a = degenerate.add(onRay(f, r[1], r[2], 2));
        degenerate.triangle(a, a, a);
        int b = degenerate.add(onRay(f, r[1], r[2], 3)), c = degenerate.add(onRay(f, 1, 1, 3));
        degenerate.triangle(b, b, c);
        int d = degenerate.add(onRay(f, r[1], r[2], 1.5) + Vec3(1e-30, 0, 0));
        int e = degenerate.add(onRay(f, r[1], r[2], 1.5));
        degenerate.triangle(d, e, c);
    }
    const double cj = (2.0 * 9 + 1) / R - 1, ci = (2.0 * 5 + 1) / R - 1;
    {
        int a = degenerate.add({-2, -2 * cj, 2}), b = degenerate.add({0.25, -2 * cj, 2}),
            c = degenerate.add({2, -2 * cj, 2});
        degenerate.triangle(a, b, c);
        int d = degenerate.add({2, 2, -2 * ci}), e = degenerate.add({2, 0, -2 * ci}),
            g = degenerate.add({2, -2, -2 * ci});
        degenerate.triangle(d, e, g);
    }
    const Mesh base = baseOccluders();
    std::vector<Vismap> plain =
        renderMaps(hemicubeScene(backend(), true, R, kSoupFrame, base.shape()), "plain");
    std::vector<Vismap> with = renderMaps(
        hemicubeScene(backend(), true, R, kSoupFrame, base.shape() + degenerate.shape()), "deg");
    ASSERT_EQ(plain.size(), 1u);
    ASSERT_EQ(with.size(), 1u);
    const int64_t differing = texelsDiffering(plain[0], with[0]);
    EXPECT_EQ(differing, 0);
    SoupCheck c = checkSoup(with[0], joinedMeshes(base, degenerate).rounded(), Vec3(0.0),
                            decisionMargin(backend(), R));
    EXPECT_EQ(c.wrong, 0) << c.firstWrong;
    EXPECT_GT(c.blocked, R * R / 8);
    report(backend(), "zero-area and collinear triangles on texel rays: texels changed " +
                          std::to_string(differing) + ", independent test wrong " +
                          std::to_string(c.wrong) + " of " + std::to_string(c.checked) +
                          " (skipped " + std::to_string(c.skipped) + ")");
    // Frames from a mesh of degenerate triangles only.
    std::string dir = freshDirectory("degframes");
    Outcome o = run(hemicubeScene(backend(), true, 16, meshFrames(0), degenerate.shape()), dir);
    EXPECT_NE(o.error.find("can be rendered: their vertices have no normal"), std::string::npos)
        << o.error;
    EXPECT_TRUE(o.files.empty());
    EXPECT_TRUE(o.failedFrames.empty());
    ASSERT_EQ(o.warnings.size(), 1u) << joined(o.warnings);
    EXPECT_NE(
        o.warnings[0].find(std::to_string(degenerate.points.size()) + " vertices have no normal"),
        std::string::npos)
        << o.warnings[0];
    fs::remove_all(dir);
}

// Skinny triangles (1 long, 2 w = 1e-2 wide: aspect 100) each crossed at distance 1 by one
// texel-centre ray at incidence alpha = 0.1 to 1e-6 rad (its plane passes sin(alpha) from the
// eye): rays nearly parallel to the triangle. Bound: every texel the independent test decides
// is right (0 may differ). A ray tracer decides an edge test in float, so a texel is decided
// when the edge test's value is above 1e-6 of its terms; for the crossing rays it is about
// alpha * w: decided for alpha >= 1e-3 (asserted), below float resolution for 1e-4 and 1e-6
// (skipped; Embree misses the 1e-6 one, the object list hits it). GL decides only texels 1/64
// of a pixel off the outline: a triangle seen this edge-on is thinner than that for alpha <=
// 1e-3, and those crossing texels are skipped too.
TEST_P(HardCaseDegenerate, SkinnyTrianglesHitByNearParallelRays) {
    const int R = kSoupR;
    struct Target {
        CubeFace face;
        int i, j;
        double alpha;
    };
    const Target targets[] = {{CubeFace::PosZ, 5, 7, 0.1},    {CubeFace::PosZ, 20, 11, 1e-2},
                              {CubeFace::PosZ, 13, 26, 1e-3}, {CubeFace::PosZ, 27, 3, 1e-4},
                              {CubeFace::PosX, 3, 9, 1e-6},   {CubeFace::PosX, 10, 22, 0.1},
                              {CubeFace::PosY, 7, 20, 1e-2},  {CubeFace::NegY, 25, 4, 1e-3}};
    const double w = 5e-3;
    Mesh skinny;
    for (const Target& t : targets) {
        const Vec3 d = glm::normalize(texelCenterDirection(t.face, t.i, t.j, R));
        const Vec3 u =
            glm::normalize(glm::cross(d, std::abs(d.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
        const Vec3 n = std::cos(t.alpha) * u + std::sin(t.alpha) * d;  // n . d = sin(alpha)
        const Vec3 e1 = glm::normalize(d - glm::dot(d, n) * n), e2 = glm::cross(n, e1);
        int a = skinny.add(d - 0.5 * e1 - w * e2), b = skinny.add(d + 0.5 * e1 - w * e2),
            c = skinny.add(d + w * e2);
        skinny.triangle(a, b, c);
    }
    std::vector<Vismap> maps =
        renderMaps(hemicubeScene(backend(), true, R, kSoupFrame, skinny.shape()), "skinny");
    ASSERT_EQ(maps.size(), 1u);
    const Mesh rounded = skinny.rounded();
    const DecisionMargin margin = decisionMargin(backend(), R);
    SoupCheck c = checkSoup(maps[0], rounded, Vec3(0.0), margin);
    EXPECT_EQ(c.wrong, 0) << c.firstWrong;
    std::string crossings;
    int decidedCrossings = 0;
    for (const Target& t : targets) {
        SoupTest s = soupTest(rounded, Vec3(0.0), floatTexelDirection(t.face, t.i, t.j, R));
        EXPECT_TRUE(s.hit);
        const bool decided = s.angular >= margin.angular && s.relative >= margin.relative;
        decidedCrossings += decided;
        if (!gl() && t.alpha >= 1e-3) {
            EXPECT_TRUE(decided) << "alpha " << t.alpha;
        }
        crossings += " " + shortNum(t.alpha) + ":" +
                     (maps[0].at(cubeFaceIndex(t.face), t.i, t.j) == 0 ? "hit" : "miss") +
                     (decided ? "" : "(skipped)");
    }
    report(backend(), "skinny near-parallel: wrong " + std::to_string(c.wrong) + " of " +
                          std::to_string(c.checked) + " decided (skipped " +
                          std::to_string(c.skipped) + "); crossing rays by alpha:" + crossings);
}

// Duplicate coplanar faces: a quad whose edges run along rows and columns of texel centres
// (the rays through them are ties), rendered alone and with (a) its triangles twice, (b) a
// reversed copy, (c) a copy split along the other diagonal, (d) a four-triangle fan of it.
// Bound: every variant's map is bit-identical to the single quad's. And a two-sided sheet (each
// triangle also reversed) as the frame mesh: its normals cancel, no vertex gets a frame (one
// warning), nothing fails.
TEST_P(HardCaseDegenerate, DuplicateCoplanarFaces) {
    const int R = kSoupR;
    auto c = [R](int k) { return (2.0 * k + 1) / R - 1; };
    const double z = 2;
    const Vec3 p00(z * c(4), -z * c(6), z), p10(z * c(20), -z * c(6), z),
        p11(z * c(20), -z * c(17), z), p01(z * c(4), -z * c(17), z);
    auto quad = [&](std::vector<std::array<Vec3, 3>> tris) {
        Mesh m;
        for (const auto& t : tris) {
            int a = m.add(t[0]), b = m.add(t[1]), d = m.add(t[2]);
            m.triangle(a, b, d);
        }
        return m;
    };
    const Mesh single = quad({{p00, p10, p11}, {p00, p11, p01}});
    const Vec3 mid = (p00 + p11) / 2.0;
    const Mesh variants[] = {
        joinedMeshes(single, single),
        joinedMeshes(single, quad({{p00, p11, p10}, {p00, p01, p11}})),
        joinedMeshes(single, quad({{p00, p10, p01}, {p10, p11, p01}})),
        joinedMeshes(single,
                     quad({{mid, p00, p10}, {mid, p10, p11}, {mid, p11, p01}, {mid, p01, p00}}))};
    std::vector<Vismap> base =
        renderMaps(hemicubeScene(backend(), true, R, kSoupFrame, single.shape()), "dup0");
    ASSERT_EQ(base.size(), 1u);
    EXPECT_GE(localTexelCount(R) - texelsNot(base[0], 0), 16 * 11);  // and the edge ties
    std::string measured;
    for (const Mesh& v : variants) {
        std::vector<Vismap> maps =
            renderMaps(hemicubeScene(backend(), true, R, kSoupFrame, v.shape()), "dup");
        ASSERT_EQ(maps.size(), 1u);
        const int64_t d = texelsDiffering(maps[0], base[0]);
        EXPECT_EQ(d, 0);
        measured += " " + std::to_string(d);
    }
    // The two-sided sheet.
    Mesh sheet;
    for (const Vec3& p : {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)})
        sheet.add(p);
    sheet.indices = {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2};
    std::string dir = freshDirectory("sheet");
    Outcome o = run(hemicubeScene(backend(), true, 16, meshFrames(0), sheet.shape()), dir);
    // No frame can be rendered: an error that says why, not an empty success.
    EXPECT_NE(o.error.find("none of the 4 frames 0:4 can be rendered"), std::string::npos)
        << o.error;
    EXPECT_TRUE(o.files.empty());
    EXPECT_TRUE(o.failedFrames.empty());
    ASSERT_EQ(o.warnings.size(), 1u) << joined(o.warnings);
    EXPECT_NE(o.warnings[0].find("4 vertices have no normal"), std::string::npos) << o.warnings[0];
    fs::remove_all(dir);
    report(backend(),
           "duplicate coplanar faces (twice, reversed, other diagonal, fan): texels "
           "changed" +
               measured + "; two-sided sheet: 4 vertices without a frame");
}

// T-junctions: the closed box of section 1 with each face split at the texel-centre coordinate
// a = 1/R into a left rectangle (two triangles) and a right one cut at b = 1/R (four triangles):
// (1/R, 1/R) is a T-vertex on the left part's edge, the line a = 1/R carries a column of texel
// centres along the T-edge, and the split points on the box's edges are T-vertices of the
// neighbouring faces. From the centre (local frames along +z and -x, a global frame) every
// texel is 0: exact.
TEST_P(HardCaseDegenerate, TJunctionsLeakNothing) {
    const int R = 16;
    const double x0 = 1.0 / R, y0 = 1.0 / R;
    WeldedMesh box;
    for (CubeFace face : kAllCubeFaces) {
        const CubeFaceBasis b = cubeFaceBasis(face);
        auto v = [&](double a, double c) {
            return box.vertex(b.forward + a * b.sAxis + c * b.tAxis);
        };
        auto tri = [&](int p, int q, int r) { box.oriented(p, q, r, b.forward); };
        tri(v(-1, -1), v(x0, -1), v(x0, 1));
        tri(v(-1, -1), v(x0, 1), v(-1, 1));
        tri(v(x0, -1), v(1, -1), v(1, y0));
        tri(v(x0, -1), v(1, y0), v(x0, y0));
        tri(v(x0, y0), v(1, y0), v(1, 1));
        tri(v(x0, y0), v(1, 1), v(x0, 1));
    }
    int64_t wrong = 0;
    for (bool local : {true, false}) {
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), local, R,
                          local ? sequenceRenderer({Vec3(0.0), Vec3(0.0)}, {{0, 0, 1}, {-1, 0, 0}},
                                                   {{0, 1, 0}, {0, 0, 1}})
                                : sequenceRenderer({Vec3(0.0)}, {{0, 0, 1}}, {{0, 1, 0}}),
                          box.shape()),
            "tjunction");
        ASSERT_EQ(maps.size(), local ? 2u : 1u);
        for (const Vismap& m : maps) wrong += texelsNot(m, 0);
    }
    EXPECT_EQ(wrong, 0);
    report(backend(),
           "T-junctions on texel rays, inside the box: texels != 0: " + std::to_string(wrong));
}

// Unreferenced vertices appended to the V-groove's mesh: near ones (inside its bounds) and a
// far one (1e6 away). They get no frame (one warning) and change no texel and no header of the
// frames of the crease vertices: bit-identical maps. (The far one used to set the scene's extent
// and so every frame's normal offset, 2^-20 of it, and the GL path's origin: 200 texels changed
// with Embree; Geometry::surfaceBounds now counts only the vertices triangles use.)
TEST_P(HardCaseDegenerate, UnreferencedVerticesChangeNothing) {
    const Mesh groove = vGrooveMesh(60, 64);
    std::vector<Vismap> base = renderMaps(
        hemicubeScene(backend(), true, 32, meshFrames(0, "auto", 0, 3), groove.shape()), "unref0");
    ASSERT_EQ(base.size(), 3u);
    std::string measured;
    for (const Vec3& extra : {Vec3(1, 2, 3), Vec3(1e6, 0, 0)}) {
        Mesh m = groove;
        m.add({0, 0, 10});
        m.add(extra);
        std::vector<std::string> warnings;
        std::vector<Vismap> maps = renderMaps(
            hemicubeScene(backend(), true, 32, meshFrames(0), m.shape()), "unref", &warnings);
        ASSERT_EQ(maps.size(), groove.points.size());
        ASSERT_EQ(warnings.size(), 1u) << joined(warnings);
        EXPECT_NE(warnings[0].find("2 vertices have no normal"), std::string::npos);
        int64_t d = 0;
        for (size_t k = 0; k < base.size(); ++k) {
            d += texelsDiffering(maps[k], base[k]);
            EXPECT_EQ(maps[k].header.position, base[k].header.position);
        }
        EXPECT_EQ(d, 0) << "unreferenced vertex at " << vec(extra);
        measured += " " + std::to_string(d);
    }
    report(backend(), "unreferenced vertices (near; 1e6 away): texels changed" + measured);
}

// ---------------------------------------------------------------------------------------------
// 7. Bad frames.

// Replaces value k of parameter `name` of the renderer (values the scene language cannot
// write: NaN).
void setRendererValue(SceneDescription& d, const char* name, size_t k, double value) {
    const Param* p = d.renderer.params.find(name);
    ASSERT_NE(p, nullptr);
    Param copy = *p;
    ASSERT_LT(k, copy.numbers.size());
    copy.numbers[k] = value;
    d.renderer.params.add(copy);
}

bool orthonormal(const Vec3& view, const Vec3& up, double tolerance) {
    return std::abs(glm::length(view) - 1) <= tolerance &&
           std::abs(glm::length(up) - 1) <= tolerance && std::abs(glm::dot(view, up)) <= tolerance;
}

// Explicit frames with bad views and ups. Bound: each bad frame (up parallel to the view,
// exactly or within the 1e-12 tolerance, or a multiple of it; a zero view or up; a NaN or
// infinite position, view or up) is not rendered, is named ("frame N is not rendered: ...") in a
// warning and in the failed frames, and the others are rendered, ups 1e-9 and 2e-11 off the view
// included; every written header is finite, its view and up orthonormal to 1e-15 (the whole
// frame's orthonormality: HardCaseFrame); a view of length 1e-300, 3 or 1e-310 (subnormal) gives
// the same map as the unit view.
TEST_P(HardCaseBadFrame, ExplicitFramesNamedNeverNaN) {
    const double inf = std::numeric_limits<double>::infinity(),
                 nan = std::numeric_limits<double>::quiet_NaN();
    struct F {
        Vec3 position, view, up;
        const char* why;   // "" = rendered
        int bad = -1;      // after parsing, component x of 0 position, 1 view, 2 up becomes
        double value = 0;  // this (NaN and infinity cannot be written in a scene file)
    };
    const Vec3 p(0.25, -0.5, 0.125), z(0, 0, 1), y(0, 1, 0);
    const std::vector<F> frames = {
        {p, z, y, ""},
        {p, z, z, "parallel"},
        {p, z, -3.0 * z, "parallel"},
        {p, z, Vec3(1e-13, 0, 1), "parallel"},
        {p, z, Vec3(1e-9, 0, 1), ""},
        {p, Vec3(0.0), y, "view direction is zero"},
        {p, z, Vec3(0.0), "up vector is zero"},
        {p, Vec3(0, 0, 1e-300), y, ""},
        {p, Vec3(0, 0, 3), y, ""},
        {p, Vec3(0, 0, 1e-310), y, ""},
        {p, z, y, "position", 0, nan},
        {p, z, y, "view direction", 1, nan},
        {p, z, y, "up vector", 2, nan},
        {p, z, y, "position", 0, inf},
        {p, z, y, "view direction", 1, -inf},
        {p, z, y, "up vector", 2, inf},
        {p, Vec3(0.3, -0.4, 0.8), Vec3(0.3, -0.4, 0.8) + 2e-11 * Vec3(0.8, 0, -0.3), ""},
    };
    std::vector<Vec3> positions, views, ups;
    for (const F& f : frames) {
        positions.push_back(f.position);
        views.push_back(f.view);
        ups.push_back(f.up);
    }
    std::string dir = freshDirectory("badframes");
    Outcome o = run(hemicubeScene(backend(), true, 16, sequenceRenderer(positions, views, ups),
                                  scaledClutter(1)),
                    dir, [&](SceneDescription& d) {
                        for (size_t k = 0; k < frames.size(); ++k) {
                            const int bad = frames[k].bad;
                            if (bad < 0) continue;
                            const char* name = bad == 1 ? "views" : bad == 2 ? "ups" : "positions";
                            setRendererValue(d, name, 3 * k, frames[k].value);
                        }
                    });
    EXPECT_EQ(o.error, "");
    std::vector<int64_t> failed;
    for (const auto& f : o.failedFrames) failed.push_back(f.first);
    std::vector<int64_t> expectedFailed;
    for (size_t k = 0; k < frames.size(); ++k)
        if (*frames[k].why) {
            expectedFailed.push_back(static_cast<int64_t>(k));
            bool named = false;
            for (const std::string& w : o.warnings)
                named = named || (w.find("frame " + std::to_string(k) + " is not rendered") !=
                                      std::string::npos &&
                                  w.find(frames[k].why) != std::string::npos);
            EXPECT_TRUE(named) << "frame " << k << " (" << frames[k].why << ")\n"
                               << joined(o.warnings);
        }
    EXPECT_EQ(failed, expectedFailed);
    const std::vector<Vismap> maps = o.maps();
    ASSERT_EQ(maps.size(), frames.size() - expectedFailed.size());
    double worst = 0;
    for (const Vismap& m : maps) {
        EXPECT_TRUE(finiteVec(m.header.position) && finiteVec(m.header.view) &&
                    finiteVec(m.header.up))
            << "frame " << m.header.frameIndex;
        EXPECT_TRUE(orthonormal(m.header.view, m.header.up, 1e-15))
            << "frame " << m.header.frameIndex << " view . up "
            << glm::dot(m.header.view, m.header.up);
        worst = std::max(worst, std::abs(glm::dot(m.header.view, m.header.up)));
    }
    // Frames 7, 8, 9 (views of length 1e-300, 3, 1e-310) equal frame 0.
    auto byIndex = [&](int64_t k) -> const Vismap* {
        for (const Vismap& m : maps)
            if (m.header.frameIndex == k) return &m;
        return nullptr;
    };
    for (int k : {7, 8, 9}) {
        ASSERT_NE(byIndex(k), nullptr);
        EXPECT_EQ(texelsDiffering(*byIndex(k), *byIndex(0)), 0) << "frame " << k;
    }
    fs::remove_all(dir);
    char b[200];
    std::snprintf(b, sizeof b,
                  "bad explicit frames: %zu of %zu refused and named, largest |view . up| of "
                  "the others %.1e",
                  failed.size(), frames.size(), worst);
    report(backend(), b);
}

// The frame's own construction (HemicubeFrame::fromView, used by the sequence renderer, and
// lookAtMatrix, used by LookAt): orthonormal to 1e-15 for ups from 1e-3 to 2e-12 off the view
// (just above the 1e-12 parallel test), at generic views. (Without the Gram-Schmidt step after
// the short cross product, x was 5.9e-6 off orthogonal to z at 2e-12.)
TEST(HardCaseFrame, NearlyParallelUpStaysOrthonormal) {
    double worst = 0;
    for (const Vec3& view : {Vec3(0, 0, 1), Vec3(0.3, -0.4, 0.8), Vec3(-1, 2, 0.5)}) {
        const Vec3 v = glm::normalize(view);
        const Vec3 side = glm::normalize(glm::cross(v, Vec3(0.6, 0.0, 0.8)));
        for (double eps : {1e-3, 1e-6, 1e-9, 1e-11, 2e-12}) {
            const Vec3 up = v + eps * side;
            std::optional<HemicubeFrame> f = HemicubeFrame::fromView(Vec3(1, 2, 3), view, up);
            ASSERT_TRUE(f.has_value()) << eps;
            Mat4 m, c;
            ASSERT_TRUE(lookAtMatrix(Vec3(1, 2, 3), Vec3(1, 2, 3) + view, up, &m, &c));
            const Vec3 axes[2][3] = {{f->x, f->y, f->z}, {Vec3(c[0]), Vec3(c[1]), Vec3(c[2])}};
            for (const auto& a : axes) {
                for (int i = 0; i < 3; ++i) {
                    worst = std::max(worst, std::abs(glm::length(a[i]) - 1));
                    for (int j = i + 1; j < 3; ++j)
                        worst = std::max(worst, std::abs(glm::dot(a[i], a[j])));
                }
                EXPECT_LT(glm::length(a[2] - v), 1e-15);
                // up stays on the +y side: the frame's y is the up's direction off the view.
                EXPECT_GT(glm::dot(a[1], side), 0.99);
            }
        }
    }
    EXPECT_LE(worst, 1e-15);
    char b[120];
    std::snprintf(b, sizeof b, "nearly parallel up (1e-3 .. 2e-12): worst orthonormality %.1e",
                  worst);
    report("core", b);
}

// Bad input that stops loading, each with a clear error: LookAt with up parallel to the view,
// with the eye on the look point, with an infinite coordinate; a vertex, a normal or a disk
// radius that is infinite or NaN; a zero normal; a vertex that overflows float once
// transformed. Bound: a SceneError naming the directive or parameter, for every one.
TEST(HardCaseBadInput, NonFiniteAndDegenerateInputIsAnError) {
    const std::string film =
        "Film \"hemicube_vismap\" \"string filename\" \"@OUT@\" \"integer xresolution\" 16 "
        "\"integer yresolution\" 16\nSampler \"hemicube_sampler\"\nSurfaceIntegrator "
        "\"visibility\"\n";
    const std::string tri = "Shape \"trianglemesh\" \"point P\" [0 0 1  1 0 1  0 1 1]";
    struct Case {
        const char* name;
        std::string text;
        std::function<void(SceneDescription&)> edit;
        const char* message;
    };
    auto setShape = [](const char* param, size_t k, double value) {
        return [=](SceneDescription& d) {
            ASSERT_FALSE(d.shapes.empty());
            Param copy = *d.shapes[0].params.find(param);
            copy.numbers[k] = value;
            d.shapes[0].params.add(copy);
        };
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<Case> cases = {
        {"LookAt up parallel",
         "LookAt 0 0 0  0 0 1  0 0 2\nCamera \"hemicube_camera\"\n" + film + "WorldBegin\n" + tri +
             "\nWorldEnd\n",
         nullptr, "LookAt: up vector is parallel to the viewing direction"},
        {"LookAt eye on look",
         "LookAt 1 1 1  1 1 1  0 1 0\nCamera \"hemicube_camera\"\n" + film + "WorldBegin\n" + tri +
             "\nWorldEnd\n",
         nullptr, "LookAt: the eye and the look-at point are the same"},
        {"LookAt infinite",
         "LookAt 1e999 0 0  0 0 1  0 1 0\nCamera \"hemicube_camera\"\n" + film + "WorldBegin\n" +
             tri + "\nWorldEnd\n",
         nullptr, "LookAt: non-finite transform"},
        {"vertex infinite",
         "Camera \"hemicube_camera\"\n" + film +
             "WorldBegin\nShape \"trianglemesh\" \"point P\" [0 0 1  1e999 0 1  0 1 1]\nWorldEnd\n",
         nullptr, "'point3 P' vertex 1 is not finite"},
        {"vertex NaN",
         "Camera \"hemicube_camera\"\n" + film + "WorldBegin\n" + tri + "\nWorldEnd\n",
         setShape("P", 4, nan), "'point3 P' vertex 1 is not finite"},
        {"normal NaN",
         "Camera \"hemicube_camera\"\n" + film + "WorldBegin\n" + tri +
             " \"normal N\" [0 0 1 0 0 1 0 0 1]\nWorldEnd\n",
         setShape("N", 6, nan), "'normal N' of vertex 2 is not finite"},
        {"normal zero",
         "Camera \"hemicube_camera\"\n" + film + "WorldBegin\n" + tri +
             " \"normal N\" [0 0 1 0 0 0 0 0 1]\nWorldEnd\n",
         nullptr, "'normal N' of vertex 1 has zero length"},
        {"vertex overflows float",
         "Camera \"hemicube_camera\"\n" + film +
             "WorldBegin\nTranslate 3e38 0 0\nShape \"trianglemesh\" \"point P\" [0 0 1  3e38 0 1 "
             " 0 1 1]\nWorldEnd\n",
         nullptr, "outside the float range"},
        {"disk radius NaN",
         "Camera \"hemicube_camera\"\n" + film +
             "WorldBegin\nShape \"disk\" \"float radius\" 1\nWorldEnd\n",
         setShape("radius", 0, nan), "radius"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        std::string dir = freshDirectory("badinput");
        Outcome o = run(c.text, dir, c.edit);
        EXPECT_NE(o.error.find(c.message), std::string::npos) << o.error;
        EXPECT_NE(o.error.find("hard_cases_test.pbrt:"), std::string::npos) << o.error;
        EXPECT_TRUE(o.files.empty());
        fs::remove_all(dir);
    }
    report("core", "non-finite or degenerate input: " + std::to_string(cases.size()) +
                       " cases, each a SceneError at its line");
}

// ---------------------------------------------------------------------------------------------
// 8. Resolution limits.

// Odd, zero, negative and mismatched resolutions of the hemicube film, the hemicube sampler,
// the fast GL integrator and the vismap film: a SceneError naming the parameter and saying
// what is wrong; nothing rendered. Too large (16384): refused; the largest (8192) loads when it
// fits in memory. Bound: the exact message for every case.
TEST(HardCaseResolution, OddZeroAndHugeResolutionsRejected) {
    auto film = [](const std::string& r) {
        return "Camera \"hemicube_camera\"\nFilm \"hemicube_vismap\" \"string filename\" "
               "\"@OUT@\" \"integer xresolution\" " +
               r + " \"integer yresolution\" " + r +
               "\nSampler \"hemicube_sampler\"\nSurfaceIntegrator \"visibility\"\nWorldBegin\n"
               "WorldEnd\n";
    };
    auto fastGl = [](const std::string& r) {
        return "Camera \"hemicube_camera\"\nFilm \"film_noop\"\nSampler \"hemicube_sampler\" "
               "\"integer xresolution\" 1 \"integer yresolution\" 1\nSurfaceIntegrator "
               "\"opengl_hemicube_visibility_fast\" \"integer xresolution\" " +
               r + " \"integer yresolution\" " + r +
               " \"string filename\" \"@OUT@\"\nWorldBegin\n"
               "WorldEnd\n";
    };
    struct Case {
        std::string text;
        const char* message;
    };
    const std::vector<Case> cases = {
        {film("0"), "hemicube_vismap: hemicube resolution 0 must be positive"},
        {film("-2"), "hemicube resolution -2 must be positive"},
        {film("7"), "hemicube resolution 7 is odd: it must be even"},
        {film("1"), "hemicube resolution 1 is odd"},
        {film("16384"), "hemicube resolution 16384 is too large (at most 8192"},
        {film("2147483646"), "is too large"},
        {"Camera \"hemicube_camera\"\nFilm \"hemicube_vismap\" \"integer xresolution\" 16 "
         "\"integer yresolution\" 32\nSampler \"hemicube_sampler\"\nWorldBegin\nWorldEnd\n",
         "hemicube faces are square"},
        {"Camera \"hemicube_camera\"\nFilm \"hemicube_vismap\" \"integer xresolution\" 16 "
         "\"integer yresolution\" 16\nSampler \"hemicube_sampler\" \"integer xresolution\" 17 "
         "\"integer yresolution\" 17\nWorldBegin\nWorldEnd\n",
         "hemicube_sampler: hemicube resolution 17 is odd"},
        {fastGl("7"),
         "surface integrator 'opengl_hemicube_visibility_fast' (the vismaps its settings name with "
         "film_noop): hemicube resolution 7 is odd"},
        {fastGl("0"),
         "(the vismaps its settings name with film_noop): hemicube resolution 0 must be "
         "positive"},
        {"Camera \"hemisphere_camera\"\nFilm \"vismap\" \"integer xresolution\" 0 \"integer "
         "yresolution\" 16\nSampler \"stratified\"\nWorldBegin\nWorldEnd\n",
         "'integer xresolution' must be between 1 and 16384, got 0"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        std::string dir = freshDirectory("resolution");
        Outcome o = run(c.text, dir);
        EXPECT_NE(o.error.find(c.message), std::string::npos) << o.error;
        EXPECT_NE(o.error.find("xresolution"), std::string::npos) << o.error;
        EXPECT_TRUE(o.files.empty());
        fs::remove_all(dir);
    }
    // 8192 loads (nothing is allocated until a frame begins) when a frame fits in memory.
    const uint64_t need = 5ull * 8192 * 8192 * 9;
    const std::string error = loadOnly(film("8192"));
    if (physicalMemoryBytes() > need) {
        EXPECT_EQ(error, "");
    } else {
        EXPECT_NE(error.find("physical memory"), std::string::npos) << error;
    }
    report("core", std::to_string(cases.size()) + " bad resolutions refused with their message");
}

// Very large films are refused before anything is allocated, naming the resolution and the
// memory needed against the machine's: an image film of 65536 x 65536 (176 GiB), checked on
// this machine when it has less; the hemicube film, the vismap film and the hemicube weight
// table against a machine of 1 GiB (memoryProblem with the memory given). Bound: the message.
TEST(HardCaseResolution, HugeFilmsRefusedBeforeAllocating) {
    const uint64_t physical = physicalMemoryBytes();
    EXPECT_GT(physical, 0u);
    const uint64_t imageBytes = 65536ull * 65536 * 44;
    const std::string image = loadOnly(
        "Film \"image\" \"integer xresolution\" 65536 \"integer yresolution\" 65536\n"
        "WorldBegin\nWorldEnd\n");
    if (physical < imageBytes) {
        EXPECT_NE(image.find("image: an image of 65536 x 65536 pixels (44 bytes a pixel) needs "
                             "176 GiB, more than the"),
                  std::string::npos)
            << image;
        EXPECT_NE(image.find("of physical memory of this machine"), std::string::npos) << image;
        EXPECT_NE(image.find("xresolution"), std::string::npos) << image;
    }
    const uint64_t GiB = 1ull << 30;
    EXPECT_EQ(memoryProblem("x", GiB, GiB), "");
    EXPECT_EQ(memoryProblem("x", GiB + 1, 0), "");  // unknown memory: no check
    EXPECT_EQ(memoryProblem("a frame of 6 faces of 8192 x 8192 texels (9 bytes a texel)",
                            6ull * 8192 * 8192 * 9, GiB),
              "a frame of 6 faces of 8192 x 8192 texels (9 bytes a texel) needs 3.38 GiB, more "
              "than the 1 GiB of physical memory of this machine");
    EXPECT_EQ(hemicubeWeightsBytes(8192),
              (7ull * 8192 * 8192 + 2ull * 8193 * 8193 + 4096ull * 8193) * 8);
    EXPECT_NE(memoryProblem("the hemicube weight table of resolution 8192",
                            hemicubeWeightsBytes(8192), GiB)
                  .find("needs 4.75 GiB"),
              std::string::npos);
    EXPECT_EQ(formatBytes(100), "100 bytes");
    EXPECT_EQ(formatBytes(3 * 1024 * 1024), "3 MiB");
    report("core", "65536^2 image film: needs " + formatBytes(imageBytes) + ", this machine " +
                       formatBytes(physical) + (physical < imageBytes ? ": refused" : ": fits"));
}

// ---------------------------------------------------------------------------------------------
// 9. The GL path at the near plane.

// Squares perpendicular to a face's axis at forward distance w, covering texels [i0, i1) x
// [j0, j1) of that face exactly (their edges on texel edges, so every texel centre is half a
// texel from them). Frame: the eye at the origin, world axes (view +z, up +y; or global).
Mesh faceSquare(CubeFace face, int i0, int j0, int i1, int j1, int R, double w) {
    const CubeFaceBasis b = cubeFaceBasis(face);
    auto corner = [&](int i, int j) {
        return w * (b.forward + (2.0 * i / R - 1) * b.sAxis + (2.0 * j / R - 1) * b.tAxis);
    };
    Mesh m;
    int a = m.add(corner(i0, j0)), c = m.add(corner(i1, j0)), d = m.add(corner(i1, j1)),
        e = m.add(corner(i0, j1));
    m.triangle(a, c, d);
    m.triangle(a, d, e);
    return m;
}

struct Square {
    const char* name;
    CubeFace face;
    int i0, j0, i1, j1;
    double w;
};

// Renders squares one scene each, with GL (near = `near`) and with Embree, and returns for
// each whether GL drew it (every covered texel 0) or lost it (every one 1); EXPECTs one or the
// other, that no other texel is blocked, and that Embree saw it whole.
std::vector<bool> glDraws(const std::vector<Square>& squares, double near, bool local, int R) {
    std::vector<bool> drawn;
    for (const Square& s : squares) {
        SCOPED_TRACE(s.name);
        const std::string world = faceSquare(s.face, s.i0, s.j0, s.i1, s.j1, R, s.w).shape();
        const std::string glParams = near > 0 ? "\"float near\" " + num(near) : "";
        std::vector<std::string> warnings;
        std::vector<Vismap> gl = renderMaps(
            hemicubeScene("gl", local, R, kSoupFrame, world, glParams), "near", &warnings);
        std::vector<Vismap> rt =
            renderMaps(hemicubeScene("embree", local, R, kSoupFrame, world), "nearrt");
        EXPECT_EQ(warnings.size(), near > 0 ? 1u : 0u) << joined(warnings);
        if (gl.size() != 1 || rt.size() != 1) {
            ADD_FAILURE() << "no map";
            drawn.push_back(false);
            continue;
        }
        int64_t inside = 0, glBlocked = 0, rtBlocked = 0, outsideBlocked = 0;
        const int f = cubeFaceIndex(s.face);
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const bool in = i >= s.i0 && i < s.i1 && j >= s.j0 && j < s.j1;
                inside += in;
                if (in) {
                    glBlocked += gl[0].at(f, i, j) == 0;
                    rtBlocked += rt[0].at(f, i, j) == 0;
                }
            }
        for (size_t g = 0; g < gl[0].faces.size(); ++g)
            for (int j = 0; j < R; ++j)
                for (int i = 0; i < R; ++i) {
                    const CubeFace face = *cubeFaceFromIndex(static_cast<int>(g));
                    const bool in =
                        static_cast<int>(g) == f && i >= s.i0 && i < s.i1 && j >= s.j0 && j < s.j1;
                    const bool computed = !local || aboveHorizon(face, i, j, R);
                    if (!in && computed) outsideBlocked += gl[0].at(static_cast<int>(g), i, j) == 0;
                }
        EXPECT_EQ(rtBlocked, inside);
        EXPECT_TRUE(glBlocked == inside || glBlocked == 0) << glBlocked << " of " << inside;
        EXPECT_EQ(outsideBlocked, 0);
        drawn.push_back(glBlocked == inside);
    }
    return drawn;
}

// The default (no near plane): squares at forward distances 2^-10, 2^-20 and 2^-30 from the eye,
// at the centre and at a corner of the top face and at a corner of a side face (and of -Z for
// the global integrator), all drawn: GL equals Embree. Then near = 2^-6: a square at a face
// corner at distance near * sqrt(3) * (1 + 2^-8) (its forward distance is 1.02 near) is drawn;
// one on the face axis at distance near * (1 - 2^-8) is not; and what decides is the forward
// distance: on the axis at 1 + 2^-8 near drawn, at the corner at (1 - 2^-8) near forward
// (distance 1.7 near, within near * sqrt(3)) lost. Bound: exact, texel by texel.
class HardCaseGlNearPlane : public ::testing::TestWithParam<bool> {};
TEST_P(HardCaseGlNearPlane, DefaultKeepsEverythingSetNearClipsByForwardDistance) {
    const bool local = GetParam();
    const int R = 32;
    const CubeFace side = local ? CubeFace::PosX : CubeFace::NegZ;
    std::vector<Square> close;
    for (int k : {10, 20, 30}) {
        const double w = std::ldexp(1.0, -k);
        close.push_back({"top centre", CubeFace::PosZ, 15, 15, 17, 17, w});
        close.push_back({"top corner", CubeFace::PosZ, 30, 30, 32, 32, w});
        close.push_back({"side corner", side, 0, 30, 2, 32, w});
    }
    const std::vector<bool> drawnDefault = glDraws(close, 0, local, R);
    for (size_t k = 0; k < close.size(); ++k)
        EXPECT_TRUE(drawnDefault[k]) << close[k].name << " at " << close[k].w;
    const double near = std::ldexp(1.0, -6), up = 1 + std::ldexp(1.0, -8),
                 down = 1 - std::ldexp(1.0, -8);
    // The corner texel (30..31) centre direction has length |d| = sqrt(1 + 2 (1 - 1.5/32)^2)
    // ~ 1.69 (sqrt(3) at the exact corner): a square at forward distance w is at distance about
    // w |d| along it.
    const double cornerLength = std::sqrt(1 + 2 * std::pow(1 - 1.5 / R, 2));
    const std::vector<Square> nearCases = {
        {"corner just beyond near sqrt 3", CubeFace::PosZ, 30, 30, 32, 32,
         near * std::sqrt(3.0) * up / cornerLength},
        {"axis just within near", CubeFace::PosZ, 15, 15, 17, 17, near * down},
        {"axis just beyond near", CubeFace::PosZ, 15, 15, 17, 17, near * up},
        {"corner within near sqrt 3, forward within near", CubeFace::PosZ, 30, 30, 32, 32,
         near * down},
        {"side corner forward just beyond near", side, 0, 30, 2, 32, near * up},
        {"side corner forward just within near", side, 0, 30, 2, 32, near * down}};
    const std::vector<bool> drawnNear = glDraws(nearCases, near, local, R);
    const std::vector<bool> want = {true, false, true, false, true, false};
    std::string measured;
    for (size_t k = 0; k < nearCases.size(); ++k) {
        EXPECT_EQ(drawnNear[k], want[k]) << nearCases[k].name;
        measured += std::string("; ") + nearCases[k].name +
                    " (w = " + shortNum(nearCases[k].w / near) +
                    " near): " + (drawnNear[k] ? "drawn" : "lost");
    }
    report(local ? "gl" : "gl global",
           "near 0: 9 squares at 2^-10..2^-30 all drawn; near 2^-6" + measured);
}
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseGlNearPlane, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                             return info.param ? "local" : "global";
                         });

// ---------------------------------------------------------------------------------------------
// 10. Frames placed on a surface by hand (core/geometry/surface_offset.h): explicit positions and
// LookAt eyes on a surface get the limit from just above it, as meshshape frames do, on every back
// end: "embree" (robust), "embree-fast" (robust off), "objectlist", "gl" (EGL, or what "auto"
// picks), "gl-osmesa", "exact" (exact_visibility, coverage maps).

std::string onSurfaceScene(const std::string& backend, bool local, int R,
                           const std::string& preamble, const std::string& world) {
    if (backend == "exact") {
        const std::string r = std::to_string(R);
        return preamble + "Camera \"" + (local ? "hemicube_camera" : "hemicube_camera_global") +
               "\"\nFilm \"film_noop\"\nSampler \"hemicube_sampler\" \"integer xresolution\" 1 "
               "\"integer yresolution\" 1\nSurfaceIntegrator \"exact_visibility\" \"string "
               "filename\" \"@OUT@\" \"integer xresolution\" " +
               r + " \"integer yresolution\" " + r + "\nWorldBegin\n" + world + "WorldEnd\n";
    }
    if (backend == "gl-osmesa")
        return hemicubeScene("gl", local, R, preamble, world, "\"string glbackend\" \"osmesa\"");
    if (backend == "embree-fast") {
        std::string text = hemicubeScene("embree", local, R, preamble, world);
        const std::string accelerator = "Accelerator \"embree\"";
        text.replace(text.find(accelerator), accelerator.size(),
                     accelerator + " \"bool robust\" \"false\"");
        return text;
    }
    return hemicubeScene(backend, local, R, preamble, world);
}

// Renders and returns the maps in frame order, whether the film or the integrator wrote them.
std::vector<Vismap> renderOnSurface(const std::string& text, const std::string& name,
                                    std::vector<std::string>* warnings = nullptr) {
    std::string dir = freshDirectory(name);
    Outcome o = run(text, dir);
    EXPECT_EQ(o.error, "");
    EXPECT_TRUE(o.failedFrames.empty()) << o.failedFrames.size() << " frames failed";
    if (warnings) *warnings = o.warnings;
    std::vector<Vismap> maps;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".vismap")
            maps.push_back(readVismapFile(entry.path().string()));
    std::sort(maps.begin(), maps.end(), [](const Vismap& a, const Vismap& b) {
        return a.header.frameIndex < b.header.frameIndex;
    });
    fs::remove_all(dir);
    return maps;
}

// Area-weighted vertex normals, computed here from the triangles (independently of the
// renderer's vertexNormals), normalized.
std::vector<Vec3> areaWeightedNormals(const Mesh& mesh) {
    std::vector<Vec3> n(mesh.points.size(), Vec3(0.0));
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const int a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        const Vec3 face =
            glm::cross(mesh.points[b] - mesh.points[a], mesh.points[c] - mesh.points[a]);
        for (int v : {a, b, c}) n[v] += face;
    }
    for (Vec3& v : n) v = glm::normalize(v);
    return n;
}

// An up vector perpendicular to the view.
Vec3 upFor(const Vec3& view) {
    const Vec3 helper = std::abs(view.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    return glm::normalize(glm::cross(view, helper));
}

std::string lookAt(const Vec3& eye, const Vec3& view) {
    const Vec3 up = upFor(view);
    return "LookAt " + vec(eye) + " " + vec(eye + view) + " " + vec(up) + "\n";
}

class HardCaseOnSurface : public HardCase {
  protected:
    // Texels that may be wrong out of `computed`: none, but 1% for the leaking back ends.
    int64_t allowedWrong(int64_t computed) const {
        return backend() == "embree-fast" ? computed / 100 : 0;
    }
};

// Explicit frames at every vertex of convex meshes (the tetrahedron and the grid box of
// VerticesOfClosedAndConvexMeshes, the thin slab), the eye exactly on the vertex: with the
// outward normal as view every computed texel is 1, with the inward one every texel is 0 (the
// frame is then inside the closed mesh). Exact. Before the rule, Embree gave 0 at the outward
// frames (the vertex's own triangles block every ray at t = 0).
TEST_P(HardCaseOnSurface, ExplicitFramesAtVerticesOfConvexMeshes) {
    std::vector<Solid> solids = convexSolids();
    for (Solid& solid : solids) solid.mesh = solid.mesh.rounded();
    const int R = backend() == "exact" ? 8 : 16;
    for (const auto& [name, mesh] : solids) {
        SCOPED_TRACE(name);
        const std::vector<Vec3> normals = areaWeightedNormals(mesh);
        for (int sign : {1, -1}) {
            std::vector<Vec3> views, ups;
            for (const Vec3& n : normals) {
                views.push_back(double(sign) * n);
                ups.push_back(upFor(n));
            }
            std::vector<Vismap> maps = renderOnSurface(
                onSurfaceScene(backend(), true, R, sequenceRenderer(mesh.points, views, ups),
                               mesh.shape()),
                "onsurface_convex");
            ASSERT_EQ(maps.size(), mesh.points.size());
            const int want = sign > 0 ? 1 : 0;
            int64_t wrong = 0;
            double worst = 0;
            for (const Vismap& m : maps) {
                wrong += texelsNot(m, want);
                worst = std::max(worst, std::abs(visibleFractions(m).cosineWeighted - want));
            }
            const int64_t computed = static_cast<int64_t>(maps.size()) * 3 * R * R;
            EXPECT_LE(wrong, allowedWrong(computed)) << (sign > 0 ? "outward" : "inward");
            if (allowedWrong(computed) == 0) {
                EXPECT_LE(worst, 1e-9) << (sign > 0 ? "outward" : "inward");
            }
            report(backend(), std::string("explicit frames on ") + name +
                                  (sign > 0 ? " outward" : " inward") + ": " +
                                  std::to_string(maps.size()) + " vertices, texels != " +
                                  std::to_string(want) + ": " + std::to_string(wrong));
        }
    }
}

// A frame on the crease of a V-groove (90 and 120 degrees) and in an inside cube corner, placed
// by hand: an explicit position on the crease or corner (sequence_renderer), and a LookAt eye
// there (still_renderer), the view along the bisector. Bound: the boundary-texel bound against
// the closed forms sin(b/2) and sqrt(3)/4 (before the rule: 0 on Embree, 0.840 instead of 0.866
// on GL at 120 degrees).
TEST_P(HardCaseOnSurface, CreaseAndCornerPlacedByHand) {
    const double L = 4096;
    const int R = backend() == "exact" ? 8 : 32;
    struct Case {
        std::string name;
        Mesh mesh;
        Vec3 view;
        Occluder occluder;
        UnoccludedFraction expected;
    };
    std::vector<Case> cases;
    for (double degrees : {90.0, 120.0})
        cases.push_back({"vgroove " + shortNum(degrees), vGrooveMesh(degrees, L), Vec3(0, 0, 1),
                         vGrooveOccluder(degrees, 0), reference::vGroove(degrees * kPi / 180)});
    cases.push_back({"cube corner", cubeCornerMesh(L), glm::normalize(Vec3(1, 1, 1)),
                     cubeCornerOccluder(0), reference::insideCubeCorner()});
    for (const Case& c : cases) {
        for (bool still : {false, true}) {
            SCOPED_TRACE(c.name + (still ? " LookAt" : " positions"));
            const std::string preamble =
                still ? lookAt(Vec3(0.0), c.view)
                      : sequenceRenderer({Vec3(0.0)}, {c.view}, {upFor(c.view)});
            std::vector<Vismap> maps = renderOnSurface(
                onSurfaceScene(backend(), true, R, preamble, c.mesh.shape()), "onsurface_crease");
            ASSERT_EQ(maps.size(), 1u);
            const double margin = finiteWallMargin(maps[0], Vec3(0.0), L);
            Occluder occluder = c.name == "cube corner"
                                    ? cubeCornerOccluder(margin)
                                    : vGrooveOccluder(c.name == "vgroove 90" ? 90 : 120, margin);
            Evaluation e = evaluate(maps[0], occluder, c.expected);
            report(backend(),
                   e.line(c.name + (still ? " LookAt" : " positions") + " R=" + std::to_string(R)));
            expectWithinBound(backend(), e);
            if (backend() == "exact") {
                // The exact method's only error is the eye's offset (2^-8 against walls of 4096).
                const VisibleFractions exact = recordedOrSummedFractions(maps[0]);
                EXPECT_NEAR(exact.cosineWeighted, c.expected.cosineWeighted, 1e-5);
                EXPECT_NEAR(exact.visible, c.expected.unweighted, 1e-5);
                // docs/accuracy.md: the bias is about half the offset (2^-8 here, 2^-20 of the
                // extent) over the walls' extent: positive and at most offset / L.
                const double bound = std::ldexp(1.0, -8) / L;
                for (double bias : {exact.cosineWeighted - c.expected.cosineWeighted,
                                    exact.visible - c.expected.unweighted}) {
                    EXPECT_GT(bias, 0.0);
                    EXPECT_LE(bias, bound);
                }
                report(backend(), c.name + (still ? " LookAt" : " positions") +
                                      ": the offset's bias on the exact fractions: cosine " +
                                      shortNum(exact.cosineWeighted - c.expected.cosineWeighted) +
                                      ", unweighted " +
                                      shortNum(exact.visible - c.expected.unweighted));
            }
        }
    }
}

// Explicit frames at bunny vertices (the pbrt-v2 bunny), positions exactly the vertices and
// views and ups those of the meshshape frames there, give the meshshape frames' maps: every
// texel equal, the eyes equal to 1e-15 of the scene's extent.
TEST_P(HardCaseOnSurface, ExplicitFramesAtBunnyVerticesEqualMeshFrames) {
    const std::string bunny = std::string(PBRT_SHARED_SCENES_DIR) + "/pbrt-v2/geometry/bunny.pbrt";
    ASSERT_TRUE(fs::exists(bunny)) << bunny;
    const std::string world = "Include \"" + bunny + "\"\n";
    const bool slow = backend() == "exact" || backend() == "objectlist";
    const int R = slow ? 8 : 16, first = 1000, count = slow ? 3 : 40;
    // The meshshape frames' placements, from the loaded geometry.
    Diagnostics diag([](const std::string&) {});
    SceneDescription description = parseSceneString(
        onSurfaceScene(backend(), true, R, meshFrames(0, "auto", first, first + count), world),
        "hard_cases_test.pbrt", diag, std::string(PBRT_SOURCE_DIR) + "/scenes");
    PluginRegistry registry;
    LoadedScene loaded = loadScene(description, registry, diag);
    const Geometry& geometry = loaded.scene->geometry();
    VertexFrameOptions options;
    std::vector<VertexPlacement> placements =
        vertexPlacements(geometry, 0, options, SourceLocation{});
    const TriangleMesh* mesh = nullptr;
    for (const TriangleMesh& m : geometry.meshes)
        if (m.origin.shapeIndex == 0) mesh = &m;
    ASSERT_NE(mesh, nullptr);
    // (Vertices without a normal get no meshshape frame and are left out here too.)
    std::vector<Vec3> positions, views, ups;
    for (int v = first; v < first + count; ++v) {
        if (placements[v].skip) continue;
        positions.push_back(Vec3(mesh->positions[v]));
        views.push_back(placements[v].view);
        ups.push_back(placements[v].up);
    }
    std::vector<Vismap> meshMaps = renderOnSurface(
        onSurfaceScene(backend(), true, R, meshFrames(0, "auto", first, first + count), world),
        "onsurface_bunny_mesh");
    std::vector<Vismap> explicitMaps = renderOnSurface(
        onSurfaceScene(backend(), true, R, sequenceRenderer(positions, views, ups), world),
        "onsurface_bunny_explicit");
    ASSERT_GE(positions.size(), static_cast<size_t>(count) * 3 / 4);
    ASSERT_EQ(meshMaps.size(), positions.size());
    ASSERT_EQ(explicitMaps.size(), positions.size());
    const Bounds3 b = geometry.surfaceBounds();
    const double extent = std::max({std::abs(b.lower.x), std::abs(b.lower.y), std::abs(b.lower.z),
                                    std::abs(b.upper.x), std::abs(b.upper.y), std::abs(b.upper.z)});
    int64_t differing = 0;
    double meanVisible = 0, largestEyeDifference = 0;
    for (size_t k = 0; k < positions.size(); ++k) {
        differing += texelsDiffering(meshMaps[k], explicitMaps[k]);
        if (backend() == "exact") {
            EXPECT_EQ(visibleFractions(meshMaps[k]).cosineWeighted,
                      visibleFractions(explicitMaps[k]).cosineWeighted);
        }
        largestEyeDifference =
            std::max(largestEyeDifference,
                     glm::length(meshMaps[k].header.position - explicitMaps[k].header.position));
        meanVisible += visibleFractions(explicitMaps[k]).cosineWeighted / positions.size();
    }
    EXPECT_EQ(differing, 0);
    EXPECT_LE(largestEyeDifference, 1e-15 * extent);
    // The bunny's vertices see most of their hemisphere (0.007 on Embree before the rule).
    EXPECT_GT(meanVisible, 0.5);
    report(backend(), "explicit frames at " + std::to_string(positions.size()) +
                          " bunny vertices " + std::to_string(first) + ".." +
                          std::to_string(first + count - 1) + " R=" + std::to_string(R) +
                          ": texels differing from meshshape frames " + std::to_string(differing) +
                          ", mean cosine-weighted visible " + shortNum(meanVisible));
}

// The rule keeps frames off the surfaces where they are: a frame 1e-3 above a plane keeps its
// eye exactly (bit for bit in the header), and with normaloffset 0 an explicit frame on the
// plane keeps its eye too.
TEST_P(HardCaseOnSurface, FramesOffTheSurfacesKeepTheirEye) {
    Mesh ground;
    for (const Vec3& p : {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)})
        ground.add(p);
    ground.oriented(0, 1, 2, {0, 0, 1});
    ground.oriented(0, 2, 3, {0, 0, 1});
    const Vec3 above(0.25, 0.125, 1.0 / 1024), on(0.25, 0.125, 0);
    std::string renderer =
        sequenceRenderer({above, on}, {{0, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 0}});
    std::vector<Vismap> maps =
        renderOnSurface(onSurfaceScene(backend(), true, 8, renderer, ground.shape()), "offsurface");
    ASSERT_EQ(maps.size(), 2u);
    EXPECT_EQ(maps[0].header.position, above);
    EXPECT_GT(maps[1].header.position.z, 0.0);
    EXPECT_EQ(texelsNot(maps[1], 1), 0);
    renderer.insert(renderer.size() - 1, " \"float normaloffset\" 0");
    maps = renderOnSurface(onSurfaceScene(backend(), true, 8, renderer, ground.shape()),
                           "offsurface_zero");
    ASSERT_EQ(maps.size(), 2u);
    EXPECT_EQ(maps[1].header.position, on);
}

// A view along the surface the eye lies on cannot be lifted off it: a warning says so.
TEST(HardCaseOnSurfaceWarning, ViewAlongTheSurfaceIsReported) {
    Mesh ground;
    for (const Vec3& p : {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)})
        ground.add(p);
    ground.oriented(0, 1, 2, {0, 0, 1});
    ground.oriented(0, 2, 3, {0, 0, 1});
    std::vector<std::string> warnings;
    renderOnSurface(
        onSurfaceScene("embree", true, 8, lookAt(Vec3(0.0), Vec3(1, 0, 0)), ground.shape()),
        "alongsurface", &warnings);
    EXPECT_NE(joined(warnings).find("axis runs along"), std::string::npos) << joined(warnings);
}

std::string backendName(const ::testing::TestParamInfo<const char*>& info) {
    return info.param;
}
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseClosure, ::testing::Values("embree", "objectlist", "gl"),
                         backendName);
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseCrease, ::testing::Values("embree", "gl"), backendName);
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseGrazing, ::testing::Values("embree", "gl"), backendName);
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseFarFromOrigin, ::testing::Values("embree", "gl"),
                         backendName);
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseScale, ::testing::Values("embree", "objectlist", "gl"),
                         backendName);
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseDegenerate,
                         ::testing::Values("embree", "objectlist", "gl"), backendName);
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseOnSurface,
                         ::testing::Values("embree", "embree-fast", "objectlist", "gl", "gl-osmesa",
                                           "exact"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             std::string name = info.param;
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });
INSTANTIATE_TEST_SUITE_P(HardCase, HardCaseBadFrame, ::testing::Values("embree", "gl"),
                         backendName);

}  // namespace
}  // namespace pbrt
