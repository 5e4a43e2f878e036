// attitude_make_aircraft: writes the bundled aircraft (assets/aircraft.glb), a
// low-poly binary glTF 2.0 model, the same bytes on every run and machine.
//
//   attitude_make_aircraft OUT.glb    build, self-check, write OUT.glb
//   attitude_make_aircraft --check    build and self-check only, print a summary
//
// Map of the model (SPEC sections 1 and 8). Object space is the chapter's:
// right-handed, centred at the origin, nose along +z, up along +y, so the
// port (left) wing points to +x and the starboard (right) wing to -x.
// Everything lies in [-1, 1]: span 1.98 (tip pods), length 1.94.
//
// Seen from in front (the nose points at you, so port is on your right):
//
//                       +y   fin (violet), top at y 0.44
//                        |   canopy (dark blue glass) on top, z 0.02 .. 0.60
//   green pod            |            red pod    wing roots y -0.04, tips y +0.07:
//     (O)______          |          ______(O)    about 7 degrees of dihedral
//   -x  starboard ------(+)------ port     +x
//                      nose: yellow-orange cone, apex z 0.98 (+z, toward you)
//
//   part             where                                   material(s)
//   fuselage         octagon lofted z -0.92 .. 0.80, then a  top / belly by the face's
//                    cone to the apex at z 0.98              normal; the cone: nose
//   canopy           half-hexagon lofted on the fuselage     canopy
//                    top, z 0.02 .. 0.60
//   port wing        4-point airfoil lofted x 0.06 .. 0.97,  top / belly; the outer
//                    swept, tips higher than roots           segment x > 0.76: port_tip
//   port tip pod     octagon lofted z -0.27 .. 0.22 around   port_tip
//                    the wing tip, centre x 0.94
//   port tailplane   airfoil lofted x 0.02 .. 0.36 at the    top / belly
//                    tail, z -0.66 .. -0.92
//   starboard wing,  the port parts mirrored in x = 0        the same, with
//   pod, tailplane                                           starboard_tip for port_tip
//   fin              airfoil lofted y 0.07 .. 0.44 upward,   fin
//                    swept back to z -0.965
//
// Every part is a closed solid (the fuselage holds the inner ends of the
// wings, tailplanes, fin and canopy; the pods hold the wing tips), convex or,
// for the fuselage, nearly so: all that the self-check needs is that every
// face looks away from its part's centre. Faces are planar and convex and wind
// counter-clockwise seen from outside (glTF's front face). Shading is flat:
// each face has its own vertices carrying its unit normal. One glTF primitive
// per material.
//
// Determinism: the geometry is plain double arithmetic (+ - * / and sqrt,
// which IEEE 754 rounds exactly; no sin/cos, whose last bits differ between C
// libraries; contraction into FMA is disabled in CMakeLists.txt), floats are
// written little-endian byte by byte, JSON keys come out in insertion order
// (nlohmann::ordered_json) and nlohmann's number formatting does not use the
// locale. No container here iterates in hash order.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

constexpr const char* kProg = "attitude_make_aircraft";

struct Vec3 {
    double x = 0, y = 0, z = 0;
};
Vec3 operator+(Vec3 a, Vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
Vec3 operator-(Vec3 a, Vec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
Vec3 operator*(double s, Vec3 a) {
    return {s * a.x, s * a.y, s * a.z};
}
double dot(Vec3 a, Vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double length(Vec3 a) {
    return std::sqrt(dot(a, a));
}
Vec3 lerp(Vec3 a, Vec3 b, double t) {
    return a + t * (b - a);
}
bool operator==(Vec3 a, Vec3 b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

// ---------------------------------------------------------------- materials

// Index order is the primitive order in the file.
enum Mat : std::size_t { kTop, kBelly, kPortTip, kStarboardTip, kCanopy, kNose, kFin, kMatCount };

struct MaterialDef {
    const char* name;
    std::array<double, 3> rgb;  // baseColorFactor is linear, not sRGB
};

// Chosen to stay apart from each other in every lighting: light top against a
// dark belly (so upside down reads at a glance), the navigation colours on the
// tips, and a fin colour that is none of red, green, yellow or blue.
constexpr std::array<MaterialDef, kMatCount> kMaterials{{
    {"top", {0.78, 0.80, 0.82}},            // light grey     (sRGB #e5e7ea)
    {"belly", {0.030, 0.035, 0.045}},       // charcoal       (sRGB #30353c)
    {"port_tip", {0.85, 0.02, 0.02}},       // navigation red (sRGB #ed2727), port, +x
    {"starboard_tip", {0.01, 0.55, 0.04}},  // navigation green (sRGB #19c438), starboard, -x
    {"canopy", {0.015, 0.04, 0.16}},        // dark glass blue (sRGB #21386f)
    {"nose", {1.0, 0.45, 0.0}},             // yellow-orange  (sRGB #ffb300)
    {"fin", {0.32, 0.06, 0.60}},            // violet         (sRGB #9945cb)
}};

// -------------------------------------------------------------- construction

// A planar convex polygon, counter-clockwise seen from outside its part.
struct Face {
    std::vector<Vec3> poly;
    Vec3 normal;  // unit, outward
    Mat mat;
    int part;
};

struct Model {
    std::vector<Face> faces;
    std::vector<std::string> parts;
};

// Newell's normal of a polygon: robust for any planar polygon, and equal to
// the cross product of the edges for a triangle. Not normalised.
Vec3 newell(const std::vector<Vec3>& p) {
    Vec3 n;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 a = p[i];
        const Vec3 b = p[(i + 1) % p.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

using MatFn = std::function<Mat(Vec3 normal)>;

void addTriangleLike(Model& m, std::vector<Vec3> p, int part, const MatFn& mat) {
    const Vec3 n = newell(p);
    const double len = length(n);
    if (!(len > 1e-12))
        throw std::runtime_error("degenerate face in part " +
                                 m.parts.at(static_cast<std::size_t>(part)));
    const Vec3 u = (1.0 / len) * n;
    m.faces.push_back({std::move(p), u, mat(u), part});
}

// Adds a convex polygon. Coincident neighbours are merged (a loft to an apex
// makes triangles out of quads). A quad that is not planar (the sections of a
// loft need not be similar) becomes two triangles, split along the diagonal
// that folds outward so the part stays convex.
void addPolygon(Model& m, std::vector<Vec3> p, int part, const MatFn& mat) {
    std::vector<Vec3> q;
    for (const Vec3& v : p)
        if (q.empty() || !(q.back() == v)) q.push_back(v);
    while (q.size() > 1 && q.front() == q.back())
        q.pop_back();
    if (q.size() < 3) return;
    const Vec3 n = newell(q);
    const double len = length(n);
    if (!(len > 1e-12))
        throw std::runtime_error("degenerate face in part " +
                                 m.parts.at(static_cast<std::size_t>(part)));
    const Vec3 u = (1.0 / len) * n;
    Vec3 c;
    for (const Vec3& v : q)
        c = c + v;
    c = (1.0 / static_cast<double>(q.size())) * c;
    double off = 0;
    for (const Vec3& v : q)
        off = std::max(off, std::fabs(dot(v - c, u)));
    if (off < 1e-9) {
        m.faces.push_back({std::move(q), u, mat(u), part});
        return;
    }
    if (q.size() != 4)
        throw std::runtime_error("non-planar face with more than 4 corners in part " +
                                 m.parts.at(static_cast<std::size_t>(part)));
    const Vec3 n012 = cross(q[1] - q[0], q[2] - q[0]);
    if (dot(n012, q[3] - q[0]) < 0) {  // q3 below the plane of 0,1,2: diagonal 0-2 is convex
        addTriangleLike(m, {q[0], q[1], q[2]}, part, mat);
        addTriangleLike(m, {q[0], q[2], q[3]}, part, mat);
    } else {
        addTriangleLike(m, {q[0], q[1], q[3]}, part, mat);
        addTriangleLike(m, {q[1], q[2], q[3]}, part, mat);
    }
}

using Section = std::vector<Vec3>;

// Lofts a closed solid through cross-sections ordered along a direction d;
// each section is a convex polygon counter-clockwise seen from the +d end.
// The side quad (P_k[i], P_k[i+1], P_k+1[i+1], P_k+1[i]) then winds
// counter-clockwise from outside; the last section is the +d end cap as it
// stands, the first is reversed. side(segment) picks the side faces' material
// from their normal; capFirst/capLast the caps'.
void loft(Model& m, int part, const std::vector<Section>& s,
          const std::function<MatFn(std::size_t segment)>& side, const MatFn& capFirst,
          const MatFn& capLast) {
    const std::size_t n = s.front().size();
    for (const Section& sec : s)
        if (sec.size() != n)
            throw std::runtime_error("loft sections differ in size in part " +
                                     m.parts.at(static_cast<std::size_t>(part)));
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
        const MatFn fn = side(k);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t j = (i + 1) % n;
            addPolygon(m, {s[k][i], s[k][j], s[k + 1][j], s[k + 1][i]}, part, fn);
        }
    }
    Section first(s.front().rbegin(), s.front().rend());
    addPolygon(m, first, part, capFirst);
    addPolygon(m, s.back(), part, capLast);
}

int newPart(Model& m, std::string name) {
    m.parts.push_back(std::move(name));
    return static_cast<int>(m.parts.size()) - 1;
}

MatFn constant(Mat mat) {
    return [mat](Vec3) { return mat; };
}
// Faces that look up or sideways are "top"; those that look down are belly.
MatFn topOrBelly(double threshold) {
    return [threshold](Vec3 n) { return n.y >= threshold ? kTop : kBelly; };
}

// The mirror image of a part in the plane x = 0: negating x flips the winding,
// so the corner order is reversed to keep faces counter-clockwise from outside.
void mirrorPart(Model& m, int from, std::string name) {
    const int to = newPart(m, std::move(name));
    const std::size_t count = m.faces.size();
    for (std::size_t f = 0; f < count; ++f) {
        const Face src = m.faces[f];
        if (src.part != from) continue;
        Face dst{{}, {-src.normal.x, src.normal.y, src.normal.z}, src.mat, to};
        for (auto it = src.poly.rbegin(); it != src.poly.rend(); ++it)
            dst.poly.push_back({-it->x, it->y, it->z});
        if (dst.mat == kPortTip) dst.mat = kStarboardTip;
        m.faces.push_back(std::move(dst));
    }
}

// Octagon of half-width w and half-height h about (0, cy) at z, flat on top,
// bottom and sides. k is where the slanted faces meet the flat ones (a
// regular octagon would have k = sqrt(2) - 1; a little fuller looks better).
Section octagon(double z, double w, double h, double cy) {
    constexpr double k = 0.45;
    return {{w, cy + k * h, z},  {k * w, cy + h, z},  {-k * w, cy + h, z}, {-w, cy + k * h, z},
            {-w, cy - k * h, z}, {-k * w, cy - h, z}, {k * w, cy - h, z},  {w, cy - k * h, z}};
}

// Airfoil section of a surface lofted along +x: leading edge, lower crest,
// trailing edge, upper crest; counter-clockwise seen from +x (where -z is to
// the right). Thickness t, crest at 35% of the chord, more of it above.
Section airfoilX(double x, double y, double zLead, double zTrail, double t) {
    const double zc = zLead + 0.35 * (zTrail - zLead);
    return {{x, y, zLead}, {x, y - 0.4 * t, zc}, {x, y, zTrail}, {x, y + 0.6 * t, zc}};
}

// The same for the fin, lofted along +y: +x side, trailing edge, -x side,
// leading edge (counter-clockwise seen from above).
Section airfoilY(double y, double zLead, double zTrail, double t) {
    const double zc = zLead + 0.4 * (zTrail - zLead);
    return {{0.5 * t, y, zc}, {0, y, zTrail}, {-0.5 * t, y, zc}, {0, y, zLead}};
}

Model buildAircraft() {
    Model m;

    // Fuselage, tail to nose. Columns: z, half-width, half-height, centre y.
    // The half-width profile is concave along z, so the loft stays convex; the
    // tail sweeps up a little.
    {
        const int part = newPart(m, "fuselage");
        const std::array<std::array<double, 4>, 6> st{{
            {-0.92, 0.030, 0.040, 0.065},
            {-0.55, 0.075, 0.085, 0.035},
            {0.05, 0.125, 0.140, 0.010},
            {0.45, 0.125, 0.140, 0.010},
            {0.70, 0.095, 0.100, 0.000},
            {0.80, 0.070, 0.070, 0.000},
        }};
        std::vector<Section> s;
        for (const auto& r : st)
            s.push_back(octagon(r[0], r[1], r[2], r[3]));
        s.push_back(Section(8, Vec3{0, 0, 0.98}));  // apex of the nose cone
        const std::size_t noseSegment = s.size() - 2;
        loft(
            m, part, s,
            [noseSegment](std::size_t k) {
                return k == noseSegment ? constant(kNose) : topOrBelly(-0.3);
            },
            constant(kTop), constant(kNose));
    }

    // Canopy: a half-hexagon on a flat base (buried in the fuselage at y 0.08),
    // lofted rear to front. Columns: z, half-width, height above the base.
    {
        const int part = newPart(m, "canopy");
        constexpr double base = 0.08;
        const std::array<std::array<double, 3>, 4> st{{
            {0.02, 0.030, 0.090},
            {0.22, 0.075, 0.140},
            {0.42, 0.080, 0.145},
            {0.60, 0.035, 0.070},
        }};
        std::vector<Section> s;
        for (const auto& r : st) {
            const double z = r[0], w = r[1], h = r[2];
            s.push_back({{w, base, z},
                         {0.85 * w, base + 0.55 * h, z},
                         {0.45 * w, base + h, z},
                         {-0.45 * w, base + h, z},
                         {-0.85 * w, base + 0.55 * h, z},
                         {-w, base, z}});
        }
        loft(
            m, part, s, [](std::size_t) { return constant(kCanopy); }, constant(kCanopy),
            constant(kCanopy));
    }

    // Port wing, root (inside the fuselage) to tip. The root-to-tip line climbs
    // 0.112 over 0.91, about 7 degrees of dihedral; the leading edge is swept
    // back, the trailing edge nearly straight. The red tip is the outer segment
    // of the same straight loft, so the wing stays one convex solid.
    const int portWing = newPart(m, "port wing");
    {
        const Section root = airfoilX(0.06, -0.040, 0.26, -0.16, 0.070);
        const Section tip = airfoilX(0.97, 0.072, 0.02, -0.17, 0.036);
        const double tBreak = (0.76 - 0.06) / (0.97 - 0.06);
        Section brk;
        for (std::size_t i = 0; i < root.size(); ++i)
            brk.push_back(lerp(root[i], tip[i], tBreak));
        loft(
            m, portWing, {root, brk, tip},
            [](std::size_t k) { return k == 1 ? constant(kPortTip) : topOrBelly(0.0); },
            topOrBelly(0.0), constant(kPortTip));
    }
    mirrorPart(m, portWing, "starboard wing");

    // Port tip pod (a tip tank around the end of the wing), all red. The wing's
    // own tip is thin and nearly edge-on from the front and the rear, the views
    // where left and right are otherwise indistinguishable; the pod keeps the
    // navigation colour visible there. Columns: z, radius; pointed at both ends.
    const int portPod = newPart(m, "port tip pod");
    {
        constexpr double x = 0.94, y = 0.072;
        const std::array<std::array<double, 2>, 4> st{
            {{-0.19, 0.035}, {-0.02, 0.050}, {0.08, 0.050}, {0.16, 0.030}}};
        std::vector<Section> s{Section(8, Vec3{x, y, -0.27})};
        for (const auto& r : st) {
            Section sec = octagon(r[0], r[1], r[1], y);
            for (Vec3& v : sec)
                v.x += x;
            s.push_back(std::move(sec));
        }
        s.push_back(Section(8, Vec3{x, y, 0.22}));
        // Both end caps collapse to a point and are dropped.
        loft(
            m, portPod, s, [](std::size_t) { return constant(kPortTip); }, constant(kPortTip),
            constant(kPortTip));
    }
    mirrorPart(m, portPod, "starboard tip pod");

    // Port half of the tailplane, level, through the tail cone.
    const int portTail = newPart(m, "port tailplane");
    loft(
        m, portTail,
        {airfoilX(0.02, 0.060, -0.66, -0.90, 0.028), airfoilX(0.36, 0.066, -0.80, -0.92, 0.016)},
        [](std::size_t) { return topOrBelly(0.0); }, topOrBelly(0.0), topOrBelly(0.0));
    mirrorPart(m, portTail, "starboard tailplane");

    // Fin, from inside the top of the tail cone upward, swept back.
    {
        const int part = newPart(m, "fin");
        loft(
            m, part, {airfoilY(0.07, -0.50, -0.91, 0.040), airfoilY(0.44, -0.78, -0.965, 0.016)},
            [](std::size_t) { return constant(kFin); }, constant(kFin), constant(kFin));
    }
    return m;
}

// ------------------------------------------------------------ mesh buffers

struct Primitive {
    std::vector<std::array<float, 3>> pos, nrm;
    std::vector<int> vertexPart;  // for the self-check only, never written
    std::vector<std::uint16_t> idx;
};

std::array<float, 3> toFloat(Vec3 v) {
    return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

// Faces to one indexed primitive per material, in face order: a face's
// corners are its own vertices (flat shading), its triangles a fan.
std::array<Primitive, kMatCount> toPrimitives(const Model& m) {
    std::array<Primitive, kMatCount> prims;
    for (const Face& f : m.faces) {
        Primitive& p = prims[f.mat];
        const std::size_t first = p.pos.size();
        if (first + f.poly.size() > 65535)
            throw std::runtime_error("too many vertices for 16-bit indices");
        for (const Vec3& v : f.poly) {
            p.pos.push_back(toFloat(v));
            p.nrm.push_back(toFloat(f.normal));
            p.vertexPart.push_back(f.part);
        }
        for (std::size_t i = 1; i + 1 < f.poly.size(); ++i) {
            p.idx.push_back(static_cast<std::uint16_t>(first));
            p.idx.push_back(static_cast<std::uint16_t>(first + i));
            p.idx.push_back(static_cast<std::uint16_t>(first + i + 1));
        }
    }
    return prims;
}

// -------------------------------------------------------------- self-check

Vec3 toVec(const std::array<float, 3>& a) {
    return {static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2])};
}

struct Stats {
    std::size_t triangles = 0, vertices = 0;
    std::array<float, 3> min{}, max{};
};

// Checks exactly the numbers that will be written (float positions and
// normals, u16 indices). Throws on the first failure.
Stats check(const Model& m, const std::array<Primitive, kMatCount>& prims) {
    auto fail = [](const std::string& what) { throw std::runtime_error("self-check: " + what); };
    const std::size_t nParts = m.parts.size();

    // Part centres from the written vertices. Each part is convex, so its
    // vertex mean is inside it and every face must look away from it.
    std::vector<Vec3> centre(nParts);
    std::vector<double> count(nParts, 0.0);
    Stats st;
    st.min = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
              std::numeric_limits<float>::max()};
    st.max = {-st.min[0], -st.min[1], -st.min[2]};
    for (const Primitive& p : prims) {
        for (std::size_t v = 0; v < p.pos.size(); ++v) {
            const auto part = static_cast<std::size_t>(p.vertexPart[v]);
            centre[part] = centre[part] + toVec(p.pos[v]);
            count[part] += 1.0;
            for (std::size_t a = 0; a < 3; ++a) {
                const float c = p.pos[v][a];
                if (!(c >= -1.0f && c <= 1.0f)) fail("a position lies outside [-1, 1]");
                st.min[a] = std::min(st.min[a], c);
                st.max[a] = std::max(st.max[a], c);
            }
            const double nl = length(toVec(p.nrm[v]));
            if (std::fabs(nl - 1.0) > 1e-6) fail("a normal is not unit length");
        }
        st.vertices += p.pos.size();
    }
    for (std::size_t i = 0; i < nParts; ++i) {
        if (count[i] == 0) fail("part " + m.parts[i] + " has no vertices");
        centre[i] = (1.0 / count[i]) * centre[i];
    }

    // Directed edges per part, by exact float corner values: a closed surface
    // with consistent winding uses every edge once in each direction.
    using Key = std::array<std::uint32_t, 7>;
    std::map<Key, int> edges;
    auto key = [](std::size_t part, const std::array<float, 3>& a, const std::array<float, 3>& b) {
        return Key{static_cast<std::uint32_t>(part),   std::bit_cast<std::uint32_t>(a[0]),
                   std::bit_cast<std::uint32_t>(a[1]), std::bit_cast<std::uint32_t>(a[2]),
                   std::bit_cast<std::uint32_t>(b[0]), std::bit_cast<std::uint32_t>(b[1]),
                   std::bit_cast<std::uint32_t>(b[2])};
    };

    for (std::size_t mi = 0; mi < prims.size(); ++mi) {
        const Primitive& p = prims[mi];
        const std::string where = std::string("material ") + kMaterials[mi].name;
        if (p.idx.empty()) fail(where + " has no triangles");
        if (p.idx.size() % 3 != 0) fail(where + ": index count is not a multiple of 3");
        for (std::size_t t = 0; t < p.idx.size(); t += 3) {
            const std::size_t i0 = p.idx[t], i1 = p.idx[t + 1], i2 = p.idx[t + 2];
            if (i0 >= p.pos.size() || i1 >= p.pos.size() || i2 >= p.pos.size())
                fail(where + ": index out of range");
            const std::size_t part = static_cast<std::size_t>(p.vertexPart[i0]);
            if (static_cast<std::size_t>(p.vertexPart[i1]) != part ||
                static_cast<std::size_t>(p.vertexPart[i2]) != part)
                fail(where + ": a triangle spans two parts");
            const Vec3 a = toVec(p.pos[i0]), b = toVec(p.pos[i1]), c = toVec(p.pos[i2]);
            const Vec3 g = cross(b - a, c - a);  // counter-clockwise geometric normal
            const double gl = length(g);
            if (!(gl > 1e-7)) fail(where + ", part " + m.parts[part] + ": degenerate triangle");
            const Vec3 gu = (1.0 / gl) * g;
            for (std::size_t i : {i0, i1, i2})
                if (dot(gu, toVec(p.nrm[i])) < 0.9999)
                    fail(where + ", part " + m.parts[part] +
                         ": stored normal disagrees with the winding");
            const Vec3 mid = (1.0 / 3.0) * (a + b + c);
            if (!(dot(gu, mid - centre[part]) > 0))
                fail(where + ", part " + m.parts[part] + ": a triangle faces into its part");
            ++edges[key(part, p.pos[i0], p.pos[i1])];
            ++edges[key(part, p.pos[i1], p.pos[i2])];
            ++edges[key(part, p.pos[i2], p.pos[i0])];
            ++st.triangles;
        }
    }
    for (const auto& [k, n] : edges) {
        const Key back{k[0], k[4], k[5], k[6], k[1], k[2], k[3]};
        const auto it = edges.find(back);
        if (n != 1 || it == edges.end() || it->second != 1)
            fail("part " + m.parts[k[0]] +
                 " is not closed with consistent winding (an edge is not used once each way)");
    }

    // The conventions the model exists to show.
    auto range = [&](Mat mat, std::size_t axis) {
        float lo = std::numeric_limits<float>::max(), hi = -lo;
        for (const auto& v : prims[mat].pos) {
            lo = std::min(lo, v[axis]);
            hi = std::max(hi, v[axis]);
        }
        return std::array<float, 2>{lo, hi};
    };
    if (!(range(kPortTip, 0)[0] > 0.5f)) fail("the red (port) tip is not out on +x");
    if (!(range(kStarboardTip, 0)[1] < -0.5f)) fail("the green (starboard) tip is not out on -x");
    if (!(range(kNose, 2)[1] == st.max[2] && st.max[2] > 0.9f))
        fail("the nose marker is not the front of the model on +z");
    if (!(range(kFin, 1)[1] == st.max[1])) fail("the fin is not the top of the model on +y");
    if (!(range(kCanopy, 1)[0] > 0.0f && range(kCanopy, 2)[1] > 0.0f))
        fail("the canopy is not on top near the front");
    for (const auto& n : prims[kBelly].nrm)
        if (!(n[1] < 0)) fail("a belly face does not look down");
    for (const auto& n : prims[kTop].nrm)
        if (!(n[1] > -0.31f)) fail("a top face looks down");
    // Dihedral: the wing roots reach up to about y = 0, the tips (and their pods)
    // lie wholly above it.
    for (Mat tip : {kPortTip, kStarboardTip}) {
        const float tipLow = range(tip, 1)[0];
        if (!(tipLow > 0.0f)) fail("the wing tips are not higher than the roots (dihedral)");
    }
    if (st.max[0] - st.min[0] < 1.8f || st.max[2] - st.min[2] < 1.8f)
        fail("the model does not use most of [-1, 1]");
    if (st.triangles > 2000) fail("more than 2000 triangles");
    return st;
}

// ----------------------------------------------------------------- writing

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int s = 0; s < 32; s += 8)
        out.push_back(static_cast<std::uint8_t>((v >> s) & 0xffu));
}
void putU16(std::vector<std::uint8_t>& out, std::uint16_t v) {
    out.push_back(static_cast<std::uint8_t>(v & 0xffu));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void putF32(std::vector<std::uint8_t>& out, float f) {
    putU32(out, std::bit_cast<std::uint32_t>(f));
}

nlohmann::ordered_json vec3Json(const std::array<float, 3>& v) {
    // Each float widens exactly to double, and nlohmann prints the shortest
    // decimal that reads back as that double, so min/max are exact.
    return nlohmann::ordered_json::array(
        {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])});
}

std::vector<std::uint8_t> toGlb(const std::array<Primitive, kMatCount>& prims) {
    using nlohmann::ordered_json;
    // BIN layout: every primitive's positions, then every primitive's normals,
    // then every primitive's indices; one bufferView for each of the three
    // (the vertex views need byteStride, as several accessors share each).
    std::vector<std::uint8_t> posBytes, nrmBytes, idxBytes;
    ordered_json accessors = ordered_json::array();
    ordered_json primitives = ordered_json::array();
    for (std::size_t mi = 0; mi < prims.size(); ++mi) {
        const Primitive& p = prims[mi];
        std::array<float, 3> lo = p.pos.front(), hi = p.pos.front();
        for (const auto& v : p.pos)
            for (std::size_t a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], v[a]);
                hi[a] = std::max(hi[a], v[a]);
            }
        const std::size_t posOffset = posBytes.size(), nrmOffset = nrmBytes.size(),
                          idxOffset = idxBytes.size();
        for (const auto& v : p.pos)
            for (float c : v)
                putF32(posBytes, c);
        for (const auto& v : p.nrm)
            for (float c : v)
                putF32(nrmBytes, c);
        for (std::uint16_t i : p.idx)
            putU16(idxBytes, i);
        if (idxBytes.size() % 4 != 0) putU16(idxBytes, 0);  // keep every index accessor 4-aligned

        const std::size_t aPos = accessors.size();
        accessors.push_back({{"bufferView", 0},
                             {"byteOffset", posOffset},
                             {"componentType", 5126},
                             {"count", p.pos.size()},
                             {"type", "VEC3"},
                             {"min", vec3Json(lo)},
                             {"max", vec3Json(hi)}});
        accessors.push_back({{"bufferView", 1},
                             {"byteOffset", nrmOffset},
                             {"componentType", 5126},
                             {"count", p.nrm.size()},
                             {"type", "VEC3"}});
        accessors.push_back({{"bufferView", 2},
                             {"byteOffset", idxOffset},
                             {"componentType", 5123},
                             {"count", p.idx.size()},
                             {"type", "SCALAR"}});
        primitives.push_back({{"attributes", {{"POSITION", aPos}, {"NORMAL", aPos + 1}}},
                              {"indices", aPos + 2},
                              {"material", mi},
                              {"mode", 4}});
    }

    std::vector<std::uint8_t> bin;
    bin.insert(bin.end(), posBytes.begin(), posBytes.end());
    bin.insert(bin.end(), nrmBytes.begin(), nrmBytes.end());
    bin.insert(bin.end(), idxBytes.begin(), idxBytes.end());
    while (bin.size() % 4 != 0)
        bin.push_back(0);

    ordered_json materials = ordered_json::array();
    for (const MaterialDef& md : kMaterials)
        materials.push_back({{"name", md.name},
                             {"pbrMetallicRoughness",
                              {{"baseColorFactor", {md.rgb[0], md.rgb[1], md.rgb[2], 1.0}},
                               {"metallicFactor", 0.0},
                               {"roughnessFactor", 0.8}}}});

    ordered_json doc;
    doc["asset"] = {{"generator", "attitude make_aircraft"}, {"version", "2.0"}};
    doc["scene"] = 0;
    doc["scenes"] = ordered_json::array({{{"name", "aircraft"}, {"nodes", {0}}}});
    doc["nodes"] = ordered_json::array({{{"name", "aircraft"}, {"mesh", 0}}});
    doc["meshes"] = ordered_json::array({{{"name", "aircraft"}, {"primitives", primitives}}});
    doc["materials"] = materials;
    doc["accessors"] = accessors;
    doc["bufferViews"] = ordered_json::array({
        {{"buffer", 0},
         {"byteOffset", 0},
         {"byteLength", posBytes.size()},
         {"byteStride", 12},
         {"target", 34962}},
        {{"buffer", 0},
         {"byteOffset", posBytes.size()},
         {"byteLength", nrmBytes.size()},
         {"byteStride", 12},
         {"target", 34962}},
        {{"buffer", 0},
         {"byteOffset", posBytes.size() + nrmBytes.size()},
         {"byteLength", idxBytes.size()},
         {"target", 34963}},
    });
    doc["buffers"] = ordered_json::array({{{"byteLength", bin.size()}}});

    std::string json = doc.dump();  // compact; ASCII only
    while (json.size() % 4 != 0)
        json.push_back(' ');

    std::vector<std::uint8_t> glb;
    const std::size_t total = 12 + 8 + json.size() + 8 + bin.size();
    if (total > std::numeric_limits<std::uint32_t>::max())
        throw std::runtime_error("model too large for GLB");
    putU32(glb, 0x46546C67u);  // "glTF"
    putU32(glb, 2);
    putU32(glb, static_cast<std::uint32_t>(total));
    putU32(glb, static_cast<std::uint32_t>(json.size()));
    putU32(glb, 0x4E4F534Au);  // "JSON"
    glb.insert(glb.end(), json.begin(), json.end());
    putU32(glb, static_cast<std::uint32_t>(bin.size()));
    putU32(glb, 0x004E4942u);  // "BIN\0"
    glb.insert(glb.end(), bin.begin(), bin.end());
    return glb;
}

// Writes OUT.tmp and renames it over OUT, so OUT is never a partial file.
void writeAtomically(const std::filesystem::path& out, const std::vector<std::uint8_t>& bytes) {
    std::filesystem::path tmp = out;
    tmp += ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw std::runtime_error("cannot open '" + tmp.string() + "' for writing");
        f.write(reinterpret_cast<const char*>(bytes.data()),
                static_cast<std::streamsize>(bytes.size()));
        f.close();
        if (!f) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw std::runtime_error("cannot write '" + tmp.string() + "'");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, out, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw std::runtime_error("cannot rename '" + tmp.string() + "' to '" + out.string() +
                                 "': " + ec.message());
    }
}

void printSummary(const Model& m, const std::array<Primitive, kMatCount>& prims, const Stats& st) {
    std::printf(
        "aircraft: %zu parts, %zu faces, %zu triangles, %zu vertices, bounds [%g %g %g] .. [%g %g "
        "%g]\n",
        m.parts.size(), m.faces.size(), st.triangles, st.vertices, static_cast<double>(st.min[0]),
        static_cast<double>(st.min[1]), static_cast<double>(st.min[2]),
        static_cast<double>(st.max[0]), static_cast<double>(st.max[1]),
        static_cast<double>(st.max[2]));
    for (std::size_t mi = 0; mi < prims.size(); ++mi)
        std::printf("  %-14s %4zu triangles %5zu vertices\n", kMaterials[mi].name,
                    prims[mi].idx.size() / 3, prims[mi].pos.size());
}

constexpr const char* kUsage =
    "usage: attitude_make_aircraft OUT.glb     write the bundled aircraft\n"
    "       attitude_make_aircraft --check     self-check the geometry only\n";

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc != 2) {
            std::fprintf(stderr, "%s: error: expected one argument\n%s", kProg, kUsage);
            return 2;
        }
        const std::string_view arg = argv[1];
        if (arg == "-h" || arg == "--help") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        const bool checkOnly = arg == "--check";
        if (!checkOnly && (arg.empty() || arg.front() == '-')) {
            std::fprintf(stderr, "%s: error: unknown option '%s'\n%s", kProg, argv[1], kUsage);
            return 2;
        }
        const Model model = buildAircraft();
        const auto prims = toPrimitives(model);
        const Stats st = check(model, prims);  // never write a model that fails
        if (checkOnly) {
            printSummary(model, prims, st);
            std::puts("aircraft: self-check passed");
            return 0;
        }
        const std::vector<std::uint8_t> glb = toGlb(prims);
        writeAtomically(std::filesystem::path(argv[1]), glb);
        std::printf("%s: wrote %s (%zu bytes, %zu triangles, %zu vertices)\n", kProg, argv[1],
                    glb.size(), st.triangles, st.vertices);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", kProg, e.what());
        return 2;
    }
}
