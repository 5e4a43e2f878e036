#include "scene/frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "scene/gimbal_rings.hpp"

namespace attitude {

Color srgb_to_linear(Color c) {
    const auto f = [](float v) {
        return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    };
    return {f(c.r), f(c.g), f(c.b), c.a};
}

}  // namespace attitude

namespace attitude::scene {

namespace {

double contrast(double a, double b) {
    return (std::max(a, b) + 0.05) / (std::min(a, b) + 0.05);
}

// WCAG 2's relative luminance of a linear colour: 0.2126 r + 0.7152 g + 0.0722 b.
double luminance_of_linear(double r, double g, double b) {
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}
double luminance_of_linear(Color c) {
    return luminance_of_linear(double(c.r), double(c.g), double(c.b));
}

}  // namespace

double relative_luminance(Color srgb) {
    const Color c = srgb_to_linear(srgb);
    return luminance_of_linear(c);
}

LabelInks label_inks(Color background) {
    // The light ink is what the labels always were (0.92 linear); the dark
    // one is #1d2125 (the report's text).
    const LabelInks light{{0.92f, 0.92f, 0.92f, 1}, {0.6f, 0.6f, 0.65f, 1}, {0.7f, 0.7f, 0.7f, 1}};
    const Color grey = srgb_to_linear({0x57 / 255.0f, 0x60 / 255.0f, 0x6a / 255.0f, 1});
    const LabelInks dark{srgb_to_linear({0x1d / 255.0f, 0x21 / 255.0f, 0x25 / 255.0f, 1}), grey,
                         grey};
    const double bg = relative_luminance(background);
    return contrast(luminance_of_linear(light.main), bg) >=
                   contrast(luminance_of_linear(dark.main), bg)
               ? light
               : dark;
}

std::size_t longest_line(const std::string& text) {
    std::size_t longest = 0, run = 0;
    for (char ch : text)
        run = ch == '\n' ? (longest = std::max(longest, run), 0) : run + 1;
    return std::max(longest, run);
}

std::size_t line_count(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
}

LabelStyle label_style(const Scenario::Overlays& overlays, Color background, bool transparent,
                       int image_height, const std::vector<LabelRoom>& rooms) {
    LabelStyle style;
    // 12 pixels reads on a small figure; 9 is the least a crowded one gets.
    constexpr double kSmallest = 9, kSmallestDefault = 12;
    if (overlays.label_size) {
        style.size = float(*overlays.label_size);
    } else {
        double size = std::max(kSmallestDefault, std::round(image_height / 40.0));
        for (const LabelRoom& room : rooms) {
            if (room.longest == 0) continue;
            // The line and a pad of a third of an em on either side.
            double fits =
                double(room.width) / (double(room.longest) * kLabelAdvancePerEm + 2.0 / 3.0);
            // Down: the lines (DejaVu Sans Mono's line is 2384 / 2048 em) and
            // a pad of a third of an em above and below.
            if (room.height > 0)
                fits = std::min(
                    fits, double(room.height) / (double(room.lines) * 2384.0 / 2048.0 + 2.0 / 3.0));
            size = std::min(size, std::max(kSmallest, std::floor(fits)));
        }
        style.size = float(size);
    }
    style.pad = std::max(3.0f, std::round(style.size / 3));
    if (overlays.label_color) {
        const auto& c = *overlays.label_color;
        const Color ink = srgb_to_linear({float(c.r), float(c.g), float(c.b), float(c.a)});
        style.inks = {ink, ink, ink};
    } else {
        style.inks = label_inks(background);
    }
    if (transparent) {
        const Color& m = style.inks.main;
        const double lum = luminance_of_linear(m);
        // Against black (0) and white (1) by WCAG's ratio.
        style.halo = (lum + 0.05) / 0.05 >= 1.05 / (lum + 0.05) ? Color{0, 0, 0, 0.9f}
                                                                : Color{1, 1, 1, 0.9f};
        style.halo_width = std::max(2, static_cast<int>(std::lround(style.size / 9)));
    } else {
        style.halo = srgb_to_linear(background);
        style.halo.a = 1;
        style.halo_width = std::max(1, static_cast<int>(std::lround(style.size / 16)));
    }
    return style;
}

namespace {

// The one place the frame's defaults come from.
const Scenario& default_scenario() {
    static const Scenario s;
    return s;
}

void add_line(std::vector<LineVertex>& out, Vec3 a, Vec3 b, Color c) {
    out.push_back({{float(a.x), float(a.y), float(a.z)}, {c.r, c.g, c.b, c.a}});
    out.push_back({{float(b.x), float(b.y), float(b.z)}, {c.r, c.g, c.b, c.a}});
}

// What a viewport shows: a method piecewise or a curve through the keys.
SequenceMethod shown_by(const Cell& cell) {
    return cell.curve ? SequenceMethod{*cell.curve, Method::Slerp}
                      : SequenceMethod{Curve::Piecewise, cell.method};
}

// The keys' time a t value stands for: t itself for two keys (at 0 and 1).
double time_at(const Sequence& seq, double t) {
    return t >= 1.0 ? seq.end_time() : seq.start_time() + t * (seq.end_time() - seq.start_time());
}

// The overlays that turn with the model about the origin reach this far
// (world units: the model is fitted into [-1, 1] by default); fit framing
// holds them too (angle_of_view_in).
constexpr double kNosePathRadius = 1.3, kLocalAxisLength = 1.25;

// The point a nose direction is drawn at: pushed out onto a sphere of radius
// kNosePathRadius so that the path stays visible around the model.
Vec3 nose_point(const Mat3& rotation) {
    return kNosePathRadius * unit_vector(rotation * Vec3{0, 0, 1}).value_or(Vec3{0, 0, 1});
}

// The world-space overlays of one viewport showing `shown` at t, whose
// rotation is `rotation`.
std::vector<LineVertex> overlay_lines(const FrameSpec& spec, const Sequence& seq,
                                      SequenceMethod shown, double t, const Mat3& rotation) {
    std::vector<LineVertex> lines;
    const Scenario::Overlays& o = spec.overlays;
    if (o.world_axes) {
        add_line(lines, {0, 0, 0}, {1.6, 0, 0}, {0.9f, 0.2f, 0.2f, 1});
        add_line(lines, {0, 0, 0}, {0, 1.6, 0}, {0.2f, 0.8f, 0.2f, 1});
        add_line(lines, {0, 0, 0}, {0, 0, 1.6}, {0.25f, 0.45f, 1.0f, 1});
    }
    if (o.ground_grid)
        for (int k = -4; k <= 4; ++k) {
            const double g = k * 0.5;
            add_line(lines, {g, -1.2, -2}, {g, -1.2, 2}, {0.4f, 0.4f, 0.45f, 1});
            add_line(lines, {-2, -1.2, g}, {2, -1.2, g}, {0.4f, 0.4f, 0.45f, 1});
        }
    if (o.local_axes) {
        add_line(lines, {0, 0, 0}, kLocalAxisLength * rotation.column(0), {1.0f, 0.55f, 0.55f, 1});
        add_line(lines, {0, 0, 0}, kLocalAxisLength * rotation.column(1), {0.55f, 1.0f, 0.55f, 1});
        add_line(lines, {0, 0, 0}, kLocalAxisLength * rotation.column(2), {0.6f, 0.75f, 1.0f, 1});
    }
    if (o.nose_path) {
        // The nose tip's path over the whole motion: 64 steps a segment, at
        // most 1024 in all.
        const std::size_t segments = seq.keys().size() - 1;
        const int steps = static_cast<int>(std::min<std::size_t>(1024, 64 * segments));
        Vec3 previous{};
        for (int i = 0; i <= steps; ++i) {
            const Vec3 p = nose_point(seq.value(shown, time_at(seq, double(i) / steps)).matrix);
            if (i > 0) add_line(lines, previous, p, {1.0f, 0.8f, 0.2f, 1});
            previous = p;
        }
        if (!spec.sequence.empty()) {
            // Each key's nose as a small cross on the path, where a C1 corner
            // or the overshoot of a smooth curve can be read against it.
            const Color mark{0.35f, 0.9f, 1.0f, 1};
            for (const Keyframe& k : seq.keys()) {
                const Vec3 p = nose_point(k.key.matrix());
                for (const Vec3 d : {Vec3{0.07, 0, 0}, Vec3{0, 0.07, 0}, Vec3{0, 0, 0.07}})
                    add_line(lines, p - d, p + d, mark);
            }
        }
    }
    if (o.rotation_axis && shown.curve == Curve::Piecewise &&
        shown.method == Method::AxisAngleLerp) {
        // Eq 2.25's axis, lerped as axis-angle interpolation lerps it (on
        // the segment shown).
        const double time = time_at(seq, t);
        const std::size_t i = seq.segment_at(time);
        const auto& keys = seq.keys();
        const double u = (time - keys[i].time) / (keys[i + 1].time - keys[i].time);
        const AxisAngle aa =
            axis_angle_lerp(keys[i].key.axis_angle(), keys[i + 1].key.axis_angle(), u);
        const Vec3 a = unit_vector(aa.axis).value_or(Vec3{1, 0, 0});
        add_line(lines, -1.5 * a, 1.5 * a, {0.95f, 0.3f, 0.95f, 1});
    }
    return lines;
}

}  // namespace

FrameSpec::FrameSpec() : FrameSpec(default_scenario()) {}

FrameSpec::FrameSpec(const Scenario& s) {
    observer = observer_for_frame(s, 0);
    angle_of_view = Radians(Degrees(s.observer.fov_deg));
    fov_axis = s.observer.fov_axis;
    framing = s.observer.framing;
    near = s.observer.near;
    far = s.observer.far;
    width = s.image.width;
    height = s.image.height;
    samples = s.image.samples;
    const Rgba& b = s.image.background;
    background = {static_cast<float>(b.r), static_cast<float>(b.g), static_cast<float>(b.b),
                  static_cast<float>(b.a)};
    transparent = s.image.transparent;
    overlays = overlays_in_pixels(s);  // sizes in points at image.dpi
    light_direction = s.lighting.direction;
    ambient = s.lighting.ambient;
    layout = s.layout;
    methods = s.methods;
    curves = s.curves;
}

std::vector<Cell> layout_cells(Layout layout, const std::vector<Method>& methods,
                               const std::vector<double>& ts, int w, int h,
                               const std::vector<Curve>& curves) {
    std::vector<Cell> cells;
    // What each row (grid) or column (row) shows: the methods, then the curves.
    std::vector<Cell> shown;
    for (Method m : methods)
        shown.push_back({{}, m, 0, std::nullopt});
    for (Curve c : curves)
        shown.push_back({{}, Method::Slerp, 0, c});
    if (shown.empty() || ts.empty()) return cells;
    const auto cell = [&](int col, int cols, int row, int rows) {
        const int x0 = col * w / cols, x1 = (col + 1) * w / cols;
        const int y0 = row * h / rows, y1 = (row + 1) * h / rows;
        return Rect{x0, y0, x1 - x0, y1 - y0};
    };
    const auto at = [&](std::size_t k, Rect r, double t) {
        return Cell{r, shown[k].method, t, shown[k].curve};
    };
    const int nm = static_cast<int>(shown.size()), nt = static_cast<int>(ts.size());
    switch (layout) {
        case Layout::Single:
            cells.push_back(at(0, {0, 0, w, h}, ts.front()));
            break;
        case Layout::Row:
            for (int m = 0; m < nm; ++m)
                cells.push_back(at(static_cast<std::size_t>(m), cell(m, nm, 0, 1), ts.front()));
            break;
        case Layout::Grid:  // methods down, t across: a filmstrip per method
            for (int m = 0; m < nm; ++m)
                for (int t = 0; t < nt; ++t)
                    cells.push_back(at(static_cast<std::size_t>(m), cell(t, nt, m, nm),
                                       ts[static_cast<std::size_t>(t)]));
            break;
        case Layout::Auto: {
            // The columns that make the smaller side of a cell largest (the
            // model is framed to it); on a tie, fewer rows. Row by row, the
            // last row's cells as wide as the others'.
            int best_cols = nm;
            double best = -1;
            for (int cols = 1; cols <= nm; ++cols) {
                const int rows = (nm + cols - 1) / cols;
                const double side = std::min(double(w) / cols, double(h) / rows);
                if (side >= best - 1e-9) best = side, best_cols = cols;
            }
            const int rows = (nm + best_cols - 1) / best_cols;
            for (int m = 0; m < nm; ++m)
                cells.push_back(at(static_cast<std::size_t>(m),
                                   cell(m % best_cols, best_cols, m / best_cols, rows),
                                   ts.front()));
            break;
        }
    }
    return cells;
}

std::vector<Cell> layout_cells(const FrameSpec& spec) {
    return layout_cells(spec.layout, spec.methods, spec.ts, spec.width, spec.height, spec.curves);
}

Sequence frame_sequence(const FrameSpec& spec) {
    if (!spec.sequence.empty())
        return Sequence(spec.sequence, spec.options,
                        spec.tangents.size() == spec.sequence.size()
                            ? spec.tangents
                            : std::vector<CubicTangents>{});
    return Sequence({{0.0, spec.from}, {1.0, spec.to}}, spec.options);
}

FovAxis smaller_side(const Rect& viewport) {
    return viewport.width <= viewport.height ? FovAxis::Horizontal : FovAxis::Vertical;
}

std::optional<Radians> angle_framing_sphere(const Observer& observer, Vec3 centre, double radius) {
    const auto w = unit_vector(observer.coi - observer.eye);
    const Vec3 to_centre = centre - observer.eye;
    const double d = length(to_centre);
    if (!w || !(radius > 0) || !(d > radius)) return std::nullopt;
    const double off_axis = std::acos(std::clamp(dot(*w, to_centre) / d, -1.0, 1.0));
    const double half = off_axis + std::asin(radius / d);
    const double most = to_radians(85.0);
    if (!(half < most)) return std::nullopt;
    const double framed = std::atan(std::tan(half) / kFitShare);
    if (!(framed < most)) return std::nullopt;
    return Radians(2 * framed);
}

double radius_about_origin(const model::Model& model) {
    double most = 0;
    for (const auto& p : model.primitives)
        for (const auto& v : p.positions)
            most = std::max(most, double(v.x) * double(v.x) + double(v.y) * double(v.y) +
                                      double(v.z) * double(v.z));
    return std::sqrt(most);
}

AngleOfView angle_of_view_in(const FrameSpec& spec, const Rect& viewport) {
    AngleOfView out{spec.angle_of_view,
                    spec.fov_on_smaller_side ? smaller_side(viewport) : spec.fov_axis};
    if (spec.framing != Scenario::ObserverSettings::Framing::Fit) return out;
    // Framed to fit: the model turns about the origin, so one sphere holds it
    // at every orientation and t (a filmstrip's cells keep one scale), with
    // the nose path and the local axes, which turn with it (fitted to the
    // model alone, they ran off a tall cell's sides).
    double framed = spec.model_radius;
    if (framed > 0 && spec.overlays.nose_path) framed = std::max(framed, kNosePathRadius);
    if (framed > 0 && spec.overlays.local_axes) framed = std::max(framed, kLocalAxisLength);
    if (const auto fit = angle_framing_sphere(spec.observer, Vec3{0, 0, 0}, framed))
        out = {*fit, smaller_side(viewport)};
    return out;
}

StageMatrices stage_matrices(const FrameSpec& spec, const Rect& viewport,
                             const Mat3& object_rotation) {
    StageMatrices s;
    s.object_to_world = Mat4::affine(object_rotation);
    const auto basis = view_basis(spec.observer);
    // The scenario validated EYE != COI; a degenerate up has a fallback.
    s.world_to_eye = basis ? world_to_eye(*basis, spec.observer.eye) : Mat4::identity();
    const auto [angle, axis] = angle_of_view_in(spec, viewport);
    s.eye_to_clip = eye_to_clip({angle, axis,
                                 static_cast<double>(viewport.width) / std::max(1, viewport.height),
                                 spec.near, spec.far});
    return s;
}

DrawUniforms draw_uniforms(const StageMatrices& st, const FrameSpec& spec) {
    DrawUniforms u;
    u.object_to_world = st.object_to_world.to_column_major_float();
    u.world_to_eye = st.world_to_eye.to_column_major_float();
    u.eye_to_clip = st.eye_to_clip.to_column_major_float();
    u.normal_to_world =
        Mat4::affine(cofactor(st.object_to_world.upper3x3())).to_column_major_float();
    const Vec3 l = unit_vector(spec.light_direction).value_or(Vec3{0, 1, 0});
    u.light_to_world = {float(l.x), float(l.y), float(l.z), float(spec.ambient)};
    u.eye_position = {float(spec.observer.eye.x), float(spec.observer.eye.y),
                      float(spec.observer.eye.z), 1};
    u.line[2] = float(line_width(spec.overlays, spec.height));
    return u;
}

void fit_lines_to_background(std::vector<LineVertex>& lines, Color background) {
    const double bg = relative_luminance(background);
    if (bg <= 0.18) return;
    // Contrast (bg + 0.05) / (l + 0.05) >= 3.
    const double most = (bg + 0.05) / 3 - 0.05;
    for (LineVertex& v : lines) {
        const double l =
            luminance_of_linear(double(v.color[0]), double(v.color[1]), double(v.color[2]));
        if (l <= most) continue;
        const float k = float(std::max(0.0, most) / l);
        for (int i = 0; i < 3; ++i)
            v.color[i] *= k;
    }
}

double line_width(const Scenario::Overlays& overlays, int image_height) {
    if (overlays.line_width) return *overlays.line_width;
    // 1.5 pixels per 720 rows: 1.5 at 720p, 2.25 at 1080p, 4.5 at 2160p (at
    // least one pixel), so lines keep their weight in print as the type does.
    return std::max(1.0, 1.5 * image_height / 720.0);
}

namespace {

// For the angle methods: a key written as fixed or Euler angles in another
// kind or order than the method's is re-read in the method's (its matrix
// turned into those angles, section 2.2.1), which the numbers of the key
// do not show. The third line of the label says so, naming the first such
// key: "K1 fixed zyx -> xyz", or "K0 fixed xyz -> euler xyz" across kinds
// (short: a row's cells are narrow). Empty when nothing is re-read.
std::string reread_note(const FrameSpec& spec, Method m) {
    if (m != Method::FixedLerp && m != Method::EulerLerp) return "";
    const bool fixed = m == Method::FixedLerp;
    const auto keyed = [&](const Orientation& key) -> std::string {
        if (const auto* f = std::get_if<FixedAngles>(&key.form()))
            return fixed && f->order == spec.options.order ? "" : "fixed " + f->order.name();
        if (const auto* e = std::get_if<EulerAngles>(&key.form()))
            return !fixed && e->order == spec.options.order ? "" : "euler " + e->order.name();
        return "";  // another representation: converted, as every method converts it
    };
    const std::string kind = fixed ? "fixed" : "euler";
    const auto note = [&](const char* which, const std::string& k) {
        const bool same_kind = k.starts_with(kind);
        return std::string("\n") + which + " " + k + " -> " + (same_kind ? "" : kind + " ") +
               spec.options.order.name();
    };
    const auto& keys = spec.sequence;
    if (keys.empty()) {
        if (const std::string k0 = keyed(spec.from); !k0.empty()) return note("K0", k0);
        if (const std::string k1 = keyed(spec.to); !k1.empty()) return note("K1", k1);
        return "";
    }
    for (std::size_t i = 0; i < keys.size(); ++i)
        if (const std::string k = keyed(keys[i].key); !k.empty())
            return note(("K" + std::to_string(i)).c_str(), k);
    return "";
}

}  // namespace

std::string label_text(const FrameSpec& spec, Method m, double t) {
    const Interpolated r = interpolate(m, spec.from, spec.to, t, spec.options);
    char line[160];
    const std::string id(method_id(m));
    if (m == Method::MatrixLerp) {
        std::snprintf(line, sizeof line, "%s  t=%.2f\ndet %.3f err %.3f", id.c_str(), t,
                      r.matrix.determinant(), orthonormality_error(r.matrix));
    } else if (m == Method::Slerp) {
        // The short way turns through theta, the angle between the keys (at
        // most 180), and the angle covered is the one between K0 and q(t).
        // The long way turns through 360 - theta: past half-way that angle
        // would wrap (157.5 at t = 0.5 and 123.75, not 236.25, at t = 0.75
        // for keys 45 apart), so it is t of the whole turn.
        const double theta =
            Degrees(rotation_angle_between(spec.from.quat(), spec.to.quat())).value;
        const bool long_way = spec.options.path == QuatPath::LongWay;
        const double total = long_way ? 360.0 - theta : theta;
        const double covered =
            long_way ? t * total : Degrees(rotation_angle_between(spec.from.quat(), r.quat)).value;
        std::snprintf(line, sizeof line, "%s  t=%.2f\n%.1f of %.1f deg", id.c_str(), t, covered,
                      total);
    } else {
        const Interpolated slerp = interpolate(Method::Slerp, spec.from, spec.to, t, spec.options);
        const double from_slerp = Degrees(rotation_angle_between(r.quat, slerp.quat)).value;
        std::snprintf(line, sizeof line, "%s  t=%.2f\n%.1f deg from slerp", id.c_str(), t,
                      from_slerp < 0.05 ? 0.0 : from_slerp);
    }
    return line + reread_note(spec, m);
}

namespace {

// label_text of a sequence (or a curve) with the frame's sequence, made once
// per frame by plan_frame rather than once per label.
std::string sequence_label(const FrameSpec& spec, const Sequence& seq, SequenceMethod shown,
                           double t) {
    if (spec.sequence.empty() && shown.curve == Curve::Piecewise)
        return label_text(spec, shown.method, t);
    const SequenceSample s = seq.sample(shown, time_at(seq, t));
    char line[160];
    const std::string id(sequence_method_id(shown));
    const std::size_t k = s.segment;
    if (shown.curve == Curve::Piecewise && shown.method == Method::MatrixLerp)
        std::snprintf(line, sizeof line, "%s  time %.2f\nK%zu-K%zu  det %.3f", id.c_str(), s.time,
                      k, k + 1, s.result.matrix.determinant());
    else
        std::snprintf(line, sizeof line, "%s  time %.2f\nK%zu-K%zu  %.1f deg/s", id.c_str(), s.time,
                      k, k + 1, Degrees(Radians(length(s.angular_velocity))).value);
    const bool angles = shown.curve == Curve::FixedCatmullRom ||
                        (shown.curve == Curve::Piecewise &&
                         (shown.method == Method::FixedLerp || shown.method == Method::EulerLerp));
    return line + (angles
                       ? reread_note(spec, shown.curve == Curve::FixedCatmullRom ? Method::FixedLerp
                                                                                 : shown.method)
                       : "");
}

// overlays.gimbal_rings: the fixed-angle method's angles at each of its
// viewports' times, drawn as a gimbal over the viewport.
void add_gimbal_rings(Plan& plan, const FrameSpec& spec, const Sequence& seq,
                      const LabelStyle& label) {
    const GimbalStyle style{line_width(spec.overlays, spec.height), label.size, label.halo,
                            label.halo_width, spec.background};
    for (ViewportPlan& vp : plan.viewports) {
        if (vp.curve || vp.method != Method::FixedLerp) continue;
        // Fixed-angle lerp (Eq 2.23's angles, lerped) on the segment the
        // viewport's time is in.
        const double time = time_at(seq, vp.t);
        const std::size_t i = seq.segment_at(time);
        const auto& keys = seq.keys();
        const double u =
            std::clamp((time - keys[i].time) / (keys[i + 1].time - keys[i].time), 0.0, 1.0);
        const AxisOrder order = spec.options.order;
        const GimbalRings rings =
            gimbal_rings(fixed_lerp(keys[i].key.fixed(order), keys[i + 1].key.fixed(order), u));
        StageMatrices world = vp.stages;
        world.object_to_world = Mat4::identity();
        draw_gimbal_rings(vp, rings, order, world, draw_uniforms(world, spec), plan.frame_uniforms,
                          style, plan.labels);
    }
}

// overlays.picked_vertex: a small white cross at the vertex in every
// viewport, where each method puts it (the viewport's own stages, its
// orientation included), over everything. A dark cross three times as wide
// goes under it, so that it reads over the white fuselage as over the
// background. A vertex past the model's is not marked (Shot::create refuses
// such a scenario).
void mark_vertex(Plan& plan, int vertex) {
    const std::optional<Vec3> p =
        plan.model.model ? model_vertex(*plan.model.model, vertex) : std::nullopt;
    if (!p) return;
    const double arm = 0.06;  // in the model's units (the aircraft is about 2 long)
    std::vector<LineVertex> cross, halo;
    for (const Vec3 d : {Vec3{arm, 0, 0}, Vec3{0, arm, 0}, Vec3{0, 0, arm}})
        for (const Vec3 end : {*p - d, *p + d}) {
            cross.push_back({{float(end.x), float(end.y), float(end.z)}, {1, 1, 1, 1}});
            halo.push_back(
                {{float(end.x), float(end.y), float(end.z)}, {0.05f, 0.05f, 0.08f, 0.85f}});
        }
    const DrawState over_everything{
        .depth_test = false, .depth_write = false, .cull_back_faces = false, .blend = true};
    for (ViewportPlan& vp : plan.viewports) {
        std::optional<DrawUniforms> stages;
        for (const Draw& d : vp.draws)
            if (const auto* mesh = std::get_if<MeshDraw>(&d); mesh && !stages)
                stages = mesh->uniforms;
        if (!stages) continue;
        DrawUniforms wide = *stages;
        wide.line[2] *= 3;  // the line width in pixels (draw_uniforms)
        vp.draws.push_back(GeometryDraw{Topology::Lines, halo, wide, over_everything});
        vp.draws.push_back(GeometryDraw{Topology::Lines, cross, *stages, over_everything});
    }
}

}  // namespace

std::optional<Vec3> model_vertex(const model::Model& model, int vertex) {
    if (vertex < 0) return std::nullopt;
    auto left = static_cast<std::size_t>(vertex);
    for (const model::Primitive& primitive : model.primitives) {
        if (left < primitive.positions.size()) {
            const auto& v = primitive.positions[left];
            return Vec3{double(v.x), double(v.y), double(v.z)};
        }
        left -= primitive.positions.size();
    }
    return std::nullopt;
}

std::string label_text(const FrameSpec& spec, SequenceMethod shown, double t) {
    return sequence_label(spec, frame_sequence(spec), shown, t);
}

Plan placed_in(Plan plan, int x, int y, int width, int height) {
    const double w = plan.width, h = plan.height;
    for (ViewportPlan& vp : plan.viewports) {
        vp.rect.x += x;
        vp.rect.y += y;
    }
    for (TextRun& run : plan.labels) {
        run.x += float(x);
        run.y += float(y);
        if (run.clip.width > 0 && run.clip.height > 0) run.clip.x += x, run.clip.y += y;
    }
    // NDC x in [-1, 1] spans [x, x + w] of the larger frame; y points up,
    // so the plan's top edge (NDC +1) sits at row y from the top.
    for (LineVertex& v : plan.frame_lines) {
        const double px = x + (double(v.position[0]) + 1) * 0.5 * w;
        const double py = y + (1 - double(v.position[1])) * 0.5 * h;
        v.position[0] = float(px / width * 2 - 1);
        v.position[1] = float(1 - py / height * 2);
    }
    plan.width = width;
    plan.height = height;
    return plan;
}

Plan plan_frame(const FrameSpec& spec, const ModelRef& model) {
    Plan plan;
    plan.width = spec.width;
    plan.height = spec.height;
    plan.samples = spec.samples;
    plan.clear = spec.transparent ? Color{0, 0, 0, 0} : srgb_to_linear(spec.background);
    plan.model = model;
    plan.frame_uniforms = draw_uniforms(StageMatrices{}, spec);

    const Sequence seq = frame_sequence(spec);
    std::vector<std::string> labels;
    for (const Cell& cell : layout_cells(spec)) {
        ViewportPlan vp;
        vp.rect = cell.rect;
        if (cell.curve)
            vp.curve = cell.curve;
        else
            vp.method = cell.method;
        vp.t = cell.t;
        const SequenceMethod shown = shown_by(cell);
        const double time = time_at(seq, cell.t);
        const Interpolated r = seq.value(shown, time);
        vp.stages = stage_matrices(spec, cell.rect, r.matrix);
        vp.draws.push_back(MeshDraw{draw_uniforms(vp.stages, spec), DrawState{}, 1.0f});

        // World-space overlays: identity object-to-world, the view's stages.
        StageMatrices world = vp.stages;
        world.object_to_world = Mat4::identity();
        std::vector<LineVertex> lines = overlay_lines(spec, seq, shown, cell.t, r.matrix);
        fit_lines_to_background(lines, spec.background);
        if (!lines.empty())
            vp.draws.push_back(GeometryDraw{Topology::Lines, std::move(lines),
                                            draw_uniforms(world, spec),
                                            DrawState{.depth_test = true,
                                                      .depth_write = true,
                                                      .cull_back_faces = false,
                                                      .blend = false}});
        if (spec.overlays.key_ghosts) {
            // The keys of the segment shown (the two keys, for two).
            const DrawState ghost{
                .depth_test = true, .depth_write = false, .cull_back_faces = true, .blend = true};
            const std::size_t i = seq.segment_at(time);
            for (const Keyframe* k : {&seq.keys()[i], &seq.keys()[i + 1]})
                vp.draws.push_back(
                    MeshDraw{draw_uniforms(stage_matrices(spec, cell.rect, k->key.matrix()), spec),
                             ghost, 0.22f});
        }
        if (spec.overlays.labels) labels.push_back(sequence_label(spec, seq, shown, cell.t));
        plan.viewports.push_back(std::move(vp));
    }
    // One size for the frame: the one every label fits at.
    std::vector<LabelRoom> rooms;
    for (std::size_t i = 0; i < labels.size(); ++i)
        rooms.push_back({plan.viewports[i].rect.width, longest_line(labels[i]),
                         plan.viewports[i].rect.height, line_count(labels[i])});
    const LabelStyle style =
        label_style(spec.overlays, spec.background, spec.transparent, spec.height, rooms);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const Rect& r = plan.viewports[i].rect;
        plan.labels.push_back({std::move(labels[i]), float(r.x) + style.pad, float(r.y) + style.pad,
                               style.size, style.inks.main, style.halo, r, style.halo_width});
    }
    if (spec.overlays.gimbal_rings) add_gimbal_rings(plan, spec, seq, style);
    if (spec.overlays.picked_vertex) mark_vertex(plan, *spec.overlays.picked_vertex);
    return plan;
}

}  // namespace attitude::scene
