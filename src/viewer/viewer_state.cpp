#include "viewer/viewer_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <system_error>

#include "core/ascii.hpp"
#include "core/numbers.hpp"
#include "core/orientation_spec.hpp"
#include "scene/frame.hpp"
#include "scene/shot.hpp"

namespace attitude::viewer {

namespace {

bool finite3(const std::array<double, 3>& v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

Result<bool> check_angles(const std::array<double, 3>& degrees, const char* what) {
    if (!finite3(degrees)) return error(std::string(what) + ": the angles must be finite numbers");
    for (double d : degrees)
        if (const std::string problem = angle_degrees_problem(d); !problem.empty())
            return error(std::string(what) + ": " + problem);
    return true;
}

std::array<double, 3> degrees_of(Radians a, Radians b, Radians c) {
    return {Degrees(a).value, Degrees(b).value, Degrees(c).value};
}

// The order a fixed or Euler key was authored in, else `fallback`.
AxisOrder order_of(const Orientation& key, AxisOrder fallback) {
    if (const auto* f = std::get_if<FixedAngles>(&key.form())) return f->order;
    if (const auto* e = std::get_if<EulerAngles>(&key.form())) return e->order;
    return fallback;
}

Observer to_observer(const Scenario::ObserverSettings& o) {
    Observer observer{o.eye, o.coi};
    if (o.tilt_deg)
        observer.up = HeadTilt{Radians(Degrees(*o.tilt_deg))};
    else
        observer.up = UpHint{o.up};
    return observer;
}

std::string three_decimals(double value) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3f", value);
    return text;
}

// The shortest round trip, and never "-0".
std::string format_number(double value) {
    return shortest(value == 0 ? 0.0 : value);
}

}  // namespace

// ---- key editing ------------------------------------------------------------

KeyForms key_forms(const Orientation& key, AxisOrder order) {
    KeyForms f;
    f.authored = key.representation();
    f.spec = to_spec(key);
    f.order = order;
    const FixedAngles fixed = key.fixed(order);
    f.fixed_deg = degrees_of(fixed.a, fixed.b, fixed.c);
    const EulerAngles euler = key.euler(order);
    f.euler_deg = degrees_of(euler.a, euler.b, euler.c);
    const AxisAngle aa = key.axis_angle();
    f.axis = aa.axis;
    f.angle_deg = Degrees(aa.angle).value;
    f.quat = key.quat();
    f.exp_map = key.exp_map().v;
    f.matrix = key.matrix();
    if (const auto* look = std::get_if<DirectionCosines>(&key.form())) {
        f.look_direction = look->direction;
        f.look_up = look->up_hint;
    } else {
        // Eq 2.19: the columns are the images of the axes; the nose is +z.
        f.look_direction = f.matrix.column(2);
        f.look_up = f.matrix.column(1);
    }
    return f;
}

Result<Orientation> key_from_fixed(AxisOrder order, std::array<double, 3> degrees) {
    if (auto ok = check_angles(degrees, "fixed angles"); !ok) return ok.error();
    return Orientation(
        FixedAngles{order, Degrees(degrees[0]), Degrees(degrees[1]), Degrees(degrees[2])});
}

Result<Orientation> key_from_euler(AxisOrder order, std::array<double, 3> degrees) {
    if (auto ok = check_angles(degrees, "Euler angles"); !ok) return ok.error();
    return Orientation(
        EulerAngles{order, Degrees(degrees[0]), Degrees(degrees[1]), Degrees(degrees[2])});
}

Result<Orientation> key_from_axis_angle(Vec3 axis, double angle_deg) {
    if (!is_finite(axis) || !std::isfinite(angle_deg))
        return error("axis-angle: the axis and angle must be finite numbers");
    const auto unit = unit_vector(axis);
    if (!unit) return error("axis-angle: the axis is zero");
    if (const std::string problem = angle_degrees_problem(angle_deg); !problem.empty())
        return error("axis-angle: " + problem);
    return Orientation(AxisAngle{*unit, Degrees(angle_deg)});
}

Result<Orientation> key_from_quat(Quat q) {
    if (!is_finite(q)) return error("quaternion: the components must be finite numbers");
    const double m = std::max({std::fabs(q.w), std::fabs(q.x), std::fabs(q.y), std::fabs(q.z)});
    if (!(m > 0)) return error("quaternion: the zero quaternion is not a rotation");
    // Scaled by the largest component first so that tiny or huge inputs
    // normalise without underflow or overflow, as the spec language does.
    return Orientation(normalized((1.0 / m) * q));
}

Result<Orientation> key_from_exp_map(Vec3 v) {
    if (!is_finite(v)) return error("exponential map: the components must be finite numbers");
    if (length(v) > to_radians(kMaxAngleDegrees))
        return error("exponential map: its length is a turn of " +
                     shortest(Degrees(Radians(length(v))).value) +
                     " degrees, out of range (at most 1e9 in magnitude)");
    return Orientation(ExpMap{v});
}

Result<Orientation> key_from_matrix(const Mat3& m) {
    if (!is_finite(m)) return error("matrix: the elements must be finite numbers");
    if (!is_rotation(m, 1e-6)) {
        char text[200];
        std::snprintf(
            text, sizeof text,
            "matrix: not a rotation (needs orthonormal rows with determinant +1 within 1e-6; "
            "‖MᵀM − I‖_F = %.3g, det = %.9g)",
            orthonormality_error(m), m.determinant());
        return error(text);
    }
    return Orientation(m);
}

namespace {

// The matrix form's nine fields, row by row, and back.
std::vector<double> matrix_rows(const Mat3& m) {
    std::vector<double> v;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            v.push_back(m(i, j));
    return v;
}
Mat3 matrix_from_rows(const std::vector<double>& v) {
    Mat3 m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            m(i, j) = v[static_cast<std::size_t>(i * 3 + j)];
    return m;
}

}  // namespace

// ---- forms edited as a whole

namespace {
// Six significant digits, as the fields showed them before typing: the
// field reads at a glance, and the number it stands for keeps its precision.
std::string field_text(double value) {
    char text[64];
    std::snprintf(text, sizeof text, "%.6g", value == 0 ? 0.0 : value);
    return text;
}
}  // namespace

void FormDraft::follow(std::vector<double> current) {
    if (edited) return;
    values = std::move(current);
    texts.clear();
    for (double v : values)
        texts.push_back(field_text(v));
    typed.assign(values.size(), false);
    refusal.clear();
}

void FormDraft::type(std::size_t field, std::string text) {
    if (field >= texts.size()) return;
    texts[field] = std::move(text);
    typed[field] = true;
    edited = true;
}

Result<std::vector<double>> FormDraft::read(const std::vector<std::string>& names) const {
    std::vector<double> out = values;
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (i >= typed.size() || !typed[i]) continue;
        const auto number = parse_number(texts[i]);
        const std::string name = i < names.size() ? names[i] : "field " + std::to_string(i);
        if (!number) return error(name + ": " + number.error().message);
        out[i] = *number;
    }
    return out;
}

std::vector<std::string> form_field_names(Representation r) {
    std::vector<std::string> names;
    const char* xyz[] = {"x", "y", "z"};
    switch (r) {
        case Representation::Quaternion:
            return {"quaternion w", "quaternion x", "quaternion y", "quaternion z"};
        case Representation::Matrix:
            for (int row = 0; row < 3; ++row)
                for (int column = 0; column < 3; ++column)
                    names.push_back("matrix row " + std::to_string(row) + " column " +
                                    std::to_string(column));
            return names;
        case Representation::Look:
            for (const char* part : {"nose along", "up hint"})
                for (const char* axis : xyz)
                    names.push_back(std::string(part) + " " + axis);
            return names;
        default:
            return names;
    }
}

std::vector<std::string> observer_field_names() {
    std::vector<std::string> names;
    for (const char* part : {"EYE", "COI", "UP"})
        for (const char* axis : {"x", "y", "z"})
            names.push_back(std::string(part) + " " + axis);
    return names;
}

std::vector<double> key_form_values(const KeyForms& f, Representation r) {
    switch (r) {
        case Representation::Quaternion:
            return {f.quat.w, f.quat.x, f.quat.y, f.quat.z};
        case Representation::Matrix:
            return matrix_rows(f.matrix);
        case Representation::Look:
            return {f.look_direction.x, f.look_direction.y, f.look_direction.z,
                    f.look_up.x,        f.look_up.y,        f.look_up.z};
        default:
            return {};
    }
}

Result<Orientation> key_from_form(Representation r, const std::vector<double>& v) {
    const std::size_t wanted = r == Representation::Quaternion ? 4
                               : r == Representation::Matrix   ? 9
                               : r == Representation::Look     ? 6
                                                               : 0;
    if (wanted == 0 || v.size() != wanted)
        return error(std::string(representation_name(r)) + ": expected " + std::to_string(wanted) +
                     " numbers, got " + std::to_string(v.size()));
    switch (r) {
        case Representation::Quaternion:
            return key_from_quat({v[0], v[1], v[2], v[3]});
        case Representation::Matrix:
            return key_from_matrix(matrix_from_rows(v));
        default:
            return key_from_look({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
    }
}

std::optional<std::vector<double>> nearest_rotation_offer(const std::vector<double>& v) {
    if (v.size() != 9) return std::nullopt;
    const Mat3 m = matrix_from_rows(v);
    if (!is_finite(m) || !(m.determinant() > 0)) return std::nullopt;
    const NearestRotation nearest = nearest_rotation(m);
    if (!nearest.unique) return std::nullopt;
    const Mat3 r = to_matrix(nearest.quat);
    if (!(frobenius_norm(m - r) <= kNearRotationOffer)) return std::nullopt;
    return matrix_rows(r);
}

Result<Orientation> key_from_look(Vec3 direction, Vec3 up_hint) {
    if (!is_finite(direction) || !is_finite(up_hint))
        return error("look: the direction and up hint must be finite numbers");
    const auto d = unit_vector(direction);
    if (!d) return error("look: the direction is zero");
    const auto u = unit_vector(up_hint);
    if (!u) return error("look: the up hint is zero");
    const auto m = look_rotation(*d, *u);
    if (!m)
        return error(
            "look: the direction is parallel to the up hint, so the up (+y) axis is undefined");
    return Orientation(DirectionCosines{*d, *u, *m});
}

Result<Orientation> key_from_spec(std::string_view spec) {
    return parse_orientation_spec(spec);
}

Orientation key_in_representation(Quat q, Representation representation, AxisOrder order) {
    const Mat3 m = to_matrix(q);
    switch (representation) {
        case Representation::Fixed:
            return Orientation(fixed_from_matrix(m, order));
        case Representation::Euler:
            return Orientation(euler_from_matrix(m, order));
        case Representation::AxisAngle:
            return Orientation(axis_angle_from_quat(q));
        case Representation::Quaternion:
            return Orientation(normalized(q));
        case Representation::ExpMap:
            return Orientation(exp_from_quat(q));
        case Representation::Matrix:
            return Orientation(m);
        case Representation::Look: {
            const Vec3 d = m.column(2), up = m.column(1);
            return Orientation(DirectionCosines{d, up, look_rotation(d, up).value_or(m)});
        }
    }
    return Orientation(normalized(q));
}

// ---- time -------------------------------------------------------------------

std::string_view loop_mode_name(LoopMode mode) {
    switch (mode) {
        case LoopMode::Once:
            return "once";
        case LoopMode::Loop:
            return "loop";
        case LoopMode::PingPong:
            return "ping-pong";
    }
    return "?";
}

void Playback::set_t(double t) {
    if (std::isnan(t)) return;
    t_ = std::clamp(t, 0.0, 1.0);
}

void Playback::play() {
    if (loop_ == LoopMode::Once && t_ >= 1.0) t_ = 0.0;
    playing_ = true;
}

void Playback::set_speed(double speed) {
    if (std::isnan(speed)) return;
    speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
}

void Playback::set_frames_per_second(int fps) {
    fps_ = std::clamp(fps, 1, 1000);
}

void Playback::advance(double dt_seconds) {
    if (!playing_ || !(dt_seconds > 0) || !std::isfinite(dt_seconds)) return;
    const double distance = dt_seconds * speed_ / seconds_per_pass_;
    if (!std::isfinite(distance)) return;
    switch (loop_) {
        case LoopMode::Once:
            t_ += distance;
            if (t_ >= 1.0) {
                t_ = 1.0;
                playing_ = false;
            }
            break;
        case LoopMode::Loop:
            t_ = std::fmod(t_ + distance, 1.0);
            break;
        case LoopMode::PingPong: {
            // Unfold the bounce onto a phase in [0, 2): forward over [0, 1],
            // back over [1, 2). fmod keeps any number of bounces exact in
            // direction and in range, however large dt is.
            double phase = forward_ ? t_ : 2.0 - t_;
            phase = std::fmod(phase + distance, 2.0);
            forward_ = phase <= 1.0;
            t_ = forward_ ? phase : 2.0 - phase;
            break;
        }
    }
    // No clamp here on purpose: each branch stays in [0, 1] by construction,
    // and the tests check that, which a clamp would hide.
}

void Playback::set_seconds_per_pass(double seconds) {
    if (std::isnan(seconds)) return;
    seconds_per_pass_ = std::clamp(seconds, 0.25, 3600.0);
}

double Playback::frame_step() const {
    return speed_ / (seconds_per_pass_ * fps_);
}

void Playback::step_frame(int direction) {
    playing_ = false;
    if (direction == 0) return;
    set_t(t_ + (direction > 0 ? 1.0 : -1.0) * frame_step());
}

// ---- readouts and plots -----------------------------------------------------

MethodReadout method_readout(Method method, const Orientation& k0, const Orientation& k1, double t,
                             const InterpolationOptions& options) {
    return sequence_readout({Curve::Piecewise, method}, Sequence({{0.0, k0}, {1.0, k1}}, options),
                            t);
}

MethodReadout sequence_readout(SequenceMethod shown, const Sequence& sequence, double time) {
    const SequenceSample sample = sequence.sample(shown, time);
    const Interpolated& r = sample.result;
    const Interpolated slerp = sequence.value({Curve::Piecewise, Method::Slerp}, time);
    const InterpolationOptions& options = sequence.options();
    MethodReadout out;
    out.method = shown.method;
    if (shown.curve != Curve::Piecewise) out.curve = shown.curve;
    out.matrix = r.matrix;
    out.determinant = r.matrix.determinant();
    out.orthonormality_error = orthonormality_error(r.matrix);
    out.quat = r.quat;  // matrix lerp: its nearest rotation (docs/conventions.md)
    out.is_nearest_rotation = shown.curve == Curve::Piecewise && shown.method == Method::MatrixLerp;
    out.nearest_rotation_unique = r.nearest_rotation_unique;
    out.order = options.order;
    const FixedAngles f = fixed_from_matrix(to_matrix(r.quat), options.order);
    out.fixed_deg = degrees_of(f.a, f.b, f.c);
    const AxisAngle aa = axis_angle_from_quat(r.quat);
    out.axis = aa.axis;
    out.angle_deg = Degrees(aa.angle).value;
    out.exp_map = exp_from_quat(r.quat).v;
    out.degrees_from_slerp = Degrees(rotation_angle_between(r.quat, slerp.quat)).value;
    out.segment = sample.segment;
    out.angular_speed_deg = Degrees(Radians(length(sample.angular_velocity))).value;
    return out;
}

MethodPlot method_plot(Method method, const Orientation& k0, const Orientation& k1,
                       const InterpolationOptions& options, int samples) {
    return sequence_plot({Curve::Piecewise, method}, Sequence({{0.0, k0}, {1.0, k1}}, options),
                         samples);
}

std::string plot_title(PlotQuantity q, bool sequence) {
    switch (q) {
        case PlotQuantity::AngularSpeed:
            return sequence ? "angular speed (deg/s of the keys' time)"
                            : "angular speed (deg per unit t)";
        case PlotQuantity::DegreesFromSlerp:
            return sequence ? "degrees from piecewise slerp" : "degrees from slerp";
        case PlotQuantity::Determinant:
            return "determinant";
    }
    return "";
}

const std::vector<double>& plot_values(const MethodPlot& p, PlotQuantity q) {
    switch (q) {
        case PlotQuantity::AngularSpeed:
            return p.angular_speed_deg;
        case PlotQuantity::DegreesFromSlerp:
            return p.degrees_from_slerp;
        case PlotQuantity::Determinant:
            return p.determinant;
    }
    return p.determinant;
}

const std::vector<double>& plot_times(const MethodPlot& p, PlotQuantity q) {
    return q == PlotQuantity::AngularSpeed ? p.speed_t : p.t;
}

double nice_ceiling(double v) {
    const double decade = std::pow(10.0, std::floor(std::log10(v)));
    for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (step * decade >= v * (1 - 1e-12)) return step * decade;
    return 10 * decade;
}

PlotAxis plot_axis(PlotQuantity q, const std::vector<MethodPlot>& plots) {
    double lo = 0, hi = 0;
    for (const MethodPlot& p : plots)
        for (double v : plot_values(p, q))
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const double least = q == PlotQuantity::AngularSpeed       ? 10
                         : q == PlotQuantity::DegreesFromSlerp ? 5
                                                               : 1;
    PlotAxis axis;
    axis.lo = lo < 0 ? -nice_ceiling(-lo) : 0;
    axis.hi = std::max(least, nice_ceiling(std::max(hi, 1e-300)));
    if (q == PlotQuantity::Determinant) axis.hi = std::max(axis.hi, 1.0);
    axis.ticks = {axis.lo, 0.5 * (axis.lo + axis.hi), axis.hi};
    return axis;
}

double plot_value_at(const MethodPlot& p, PlotQuantity q, double t) {
    const std::vector<double>& ts = plot_times(p, q);
    const std::vector<double>& vs = plot_values(p, q);
    if (ts.empty() || vs.size() != ts.size()) return std::numeric_limits<double>::quiet_NaN();
    if (t <= ts.front()) return vs.front();
    if (t >= ts.back()) return vs.back();
    const auto it = std::upper_bound(ts.begin(), ts.end(), t);
    const std::size_t i = static_cast<std::size_t>(it - ts.begin());
    const double u = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
    return vs[i - 1] + u * (vs[i] - vs[i - 1]);
}

MethodPlot sequence_plot(SequenceMethod shown, const Sequence& sequence, int samples) {
    samples = std::max(samples, 2);
    MethodPlot plot;
    plot.method = shown.method;
    if (shown.curve != Curve::Piecewise) plot.curve = shown.curve;
    const double start = sequence.start_time(), span = sequence.end_time() - start;
    for (const Keyframe& k : sequence.keys())
        plot.key_t.push_back((k.time - start) / span);
    const auto time_of = [&](double t) {
        return t >= 1.0 ? sequence.end_time() : start + t * span;
    };
    const double step = 1.0 / (samples - 1);
    Quat previous;
    double previous_time = start;
    for (int i = 0; i < samples; ++i) {
        const double t = i == samples - 1 ? 1.0 : i * step;
        const double time = time_of(t);
        const Interpolated r = sequence.value(shown, time);
        const Interpolated slerp = sequence.value({Curve::Piecewise, Method::Slerp}, time);
        plot.t.push_back(t);
        plot.determinant.push_back(r.matrix.determinant());
        plot.degrees_from_slerp.push_back(
            Degrees(rotation_angle_between(r.quat, slerp.quat)).value);
        if (i > 0) {
            const double dt = t - plot.t[static_cast<std::size_t>(i - 1)];
            plot.speed_t.push_back(plot.t[static_cast<std::size_t>(i - 1)] + 0.5 * dt);
            plot.angular_speed_deg.push_back(
                Degrees(rotation_angle_between(previous, r.quat)).value / (time - previous_time));
        }
        previous = r.quat;
        previous_time = time;
    }
    return plot;
}

// ---- the window's layout -----------------------------------------------------------

bool overlaps(const Rect& a, const Rect& b) {
    return a.width > 0 && a.height > 0 && b.width > 0 && b.height > 0 && a.x < b.x + b.width &&
           b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

DockLayout dock_layout(const DockRequest& r) {
    const int w = std::max(r.window_width, 1), h = std::max(r.window_height, 1);
    const double scale = std::clamp(r.ui_scale, 0.5, 4.0);
    // A column: the user's width, at least kMinColumn points, at most
    // kMaxColumnShare of the window (which wins on a small window).
    // Too large a scale for two columns: one, up to kMaxOneColumnShare (the
    // left, holding both columns' panels, when both are on).
    const bool one_column = kMinColumn * scale > kMaxColumnShare * w;
    const double share = one_column ? kMaxOneColumnShare : kMaxColumnShare;
    const auto column = [&](bool shown, double points) {
        if (!shown) return 0;
        const double px =
            std::clamp(std::isfinite(points) ? points : kMinColumn, kMinColumn, 4000.0) * scale;
        return static_cast<int>(std::min(px, share * w));
    };
    const int left = column(r.left_shown, r.left_width);
    const int right = one_column && r.left_shown ? 0 : column(r.right_shown, r.right_width);
    const int status = std::min(static_cast<int>(kStatusHeight * scale), h / 4);
    DockLayout out;
    out.one_column = one_column && r.left_shown && r.right_shown;
    out.column_share = share;
    if (left > 0) out.left = {0, 0, left, h};
    if (right > 0) out.right = {w - right, 0, right, h};
    const int middle = std::max(w - left - right, 1);
    out.status = {left, h - status, middle, status};
    out.frame = {left, 0, middle, std::max(h - status, 1)};
    return out;
}

void ViewerState::set_column_widths(double left_points, double right_points) {
    if (std::isfinite(left_points))
        left_column_width_ = std::clamp(left_points, kMinColumn, 4000.0);
    if (std::isfinite(right_points))
        right_column_width_ = std::clamp(right_points, kMinColumn, 4000.0);
}

DockRequest ViewerState::dock_request(int window_width, int window_height, double ui_scale) const {
    return {window_width,        window_height,      ui_scale,           left_column_shown_,
            right_column_shown_, left_column_width_, right_column_width_};
}

// ---- observer navigation ------------------------------------------------------

Scenario::ObserverSettings orbited(const Scenario::ObserverSettings& observer, double dx_px,
                                   double dy_px, int viewport_width, int viewport_height) {
    const Vec3 offset = observer.eye - observer.coi;
    const double distance = length(offset);
    if (!(distance > 0) || !std::isfinite(dx_px) || !std::isfinite(dy_px)) return observer;
    const double yaw =
        std::atan2(offset.x, offset.z) - dx_px / std::max(1, viewport_width) * std::numbers::pi;
    const double limit = to_radians(kMaxOrbitElevationDeg);
    const double elevation =
        std::clamp(std::asin(std::clamp(offset.y / distance, -1.0, 1.0)) +
                       dy_px / std::max(1, viewport_height) * (0.5 * std::numbers::pi),
                   -limit, limit);
    Scenario::ObserverSettings out = observer;
    out.eye =
        observer.coi + distance * Vec3{std::cos(elevation) * std::sin(yaw), std::sin(elevation),
                                       std::cos(elevation) * std::cos(yaw)};
    return out;
}

Scenario::ObserverSettings panned(const Scenario::ObserverSettings& observer, double dx_px,
                                  double dy_px, int viewport_width, int viewport_height) {
    const auto basis = view_basis(to_observer(observer));
    if (!basis || !std::isfinite(dx_px) || !std::isfinite(dy_px)) return observer;
    const double distance = length(observer.coi - observer.eye);
    const double visible = 2.0 * distance * std::tan(0.5 * to_radians(observer.fov_deg));
    const int pixels = observer.fov_axis == FovAxis::Horizontal ? viewport_width : viewport_height;
    const double per_pixel = visible / std::max(1, pixels);
    // Dragging right moves the scene right, so the observer moves left (-u);
    // dragging down (y down on screen) moves it up (+v).
    const Vec3 shift = (-dx_px * per_pixel) * basis->u + (dy_px * per_pixel) * basis->v;
    Scenario::ObserverSettings out = observer;
    out.eye = observer.eye + shift;
    out.coi = observer.coi + shift;
    return out;
}

Scenario::ObserverSettings zoomed(const Scenario::ObserverSettings& observer, double steps) {
    const Vec3 offset = observer.eye - observer.coi;
    const double distance = length(offset);
    if (!(distance > 0) || !std::isfinite(steps)) return observer;
    const double wanted = distance * std::pow(0.9, steps);
    const double upper = std::max(kMinZoomDistance, 0.9 * observer.far);
    const double d = std::clamp(std::isfinite(wanted) ? wanted : upper, kMinZoomDistance, upper);
    Scenario::ObserverSettings out = observer;
    out.eye = observer.coi + (d / distance) * offset;
    return out;
}

// ---- picking ----------------------------------------------------------------

std::optional<VertexPick> pick_vertex(std::span<const Vec3> object_vertices,
                                      const StageMatrices& stages, const Rect& viewport,
                                      double mouse_x, double mouse_y, double max_distance_px,
                                      std::span<const std::array<std::uint32_t, 3>> triangles) {
    if (!triangles.empty()) {
        const Viewport vp{std::max(1, viewport.width), std::max(1, viewport.height)};
        std::vector<PipelinePoint> points;
        points.reserve(object_vertices.size());
        for (const Vec3& v : object_vertices)
            points.push_back(run_pipeline(stages, vp, v));
        const double mx = mouse_x - viewport.x, my = mouse_y - viewport.y;
        double nearest_depth = std::numeric_limits<double>::infinity();
        const std::array<std::uint32_t, 3>* hit = nullptr;
        for (const auto& tri : triangles) {
            if (tri[0] >= points.size() || tri[1] >= points.size() || tri[2] >= points.size())
                continue;
            const PipelinePoint &a = points[tri[0]], &b = points[tri[1]], &c = points[tri[2]];
            if (!a.screen || !b.screen || !c.screen) continue;  // a corner behind the eye
            const Vec3 pa = *a.screen, pb = *b.screen, pc = *c.screen;
            // Barycentric coordinates of the mouse in the screen triangle.
            const double det = (pb.y - pc.y) * (pa.x - pc.x) + (pc.x - pb.x) * (pa.y - pc.y);
            if (std::abs(det) < 1e-12) continue;
            const double u = ((pb.y - pc.y) * (mx - pc.x) + (pc.x - pb.x) * (my - pc.y)) / det;
            const double v = ((pc.y - pa.y) * (mx - pc.x) + (pa.x - pc.x) * (my - pc.y)) / det;
            const double w = 1 - u - v;
            if (u < 0 || v < 0 || w < 0) continue;
            const double depth = u * pa.z + v * pb.z + w * pc.z;
            if (depth < -1e-9 || depth > 1 + 1e-9 || depth >= nearest_depth) continue;
            nearest_depth = depth;
            hit = &tri;
        }
        if (hit) {
            VertexPick pick;
            double best = std::numeric_limits<double>::infinity();
            for (std::uint32_t i : *hit) {
                const double d = std::hypot(mx - points[i].screen->x, my - points[i].screen->y);
                if (d < best) best = d, pick.vertex = i;
            }
            pick.distance_px = best;
            pick.point = points[pick.vertex];
            return pick;
        }
    }
    struct Candidate {
        std::size_t index;
        double distance;
        PipelinePoint point;
    };
    std::vector<Candidate> near;
    const Viewport vp{std::max(1, viewport.width), std::max(1, viewport.height)};
    for (std::size_t i = 0; i < object_vertices.size(); ++i) {
        const PipelinePoint p = run_pipeline(stages, vp, object_vertices[i]);
        if (!p.inside || !p.screen) continue;
        const double d =
            std::hypot(mouse_x - (viewport.x + p.screen->x), mouse_y - (viewport.y + p.screen->y));
        if (d <= max_distance_px) near.push_back({i, d, p});
    }
    if (near.empty()) return std::nullopt;
    double best = near.front().distance;
    for (const auto& c : near)
        best = std::min(best, c.distance);
    // Among those within half a pixel of the nearest, the one in front.
    const Candidate* chosen = nullptr;
    for (const auto& c : near)
        if (c.distance <= best + 0.5 && (!chosen || c.point.screen->z < chosen->point.screen->z))
            chosen = &c;
    VertexPick pick;
    pick.vertex = chosen->index;
    pick.distance_px = chosen->distance;
    pick.point = chosen->point;
    return pick;
}

// ---- gimbal rings -------------------------------------------------------------

// ---- commands and shortcuts ----------------------------------------------------

std::span<const Shortcut> shortcuts() {
    static constexpr Shortcut kShortcuts[] = {
        {Command::TogglePlay, "Space", "play / pause"},
        {Command::StepForward, "Right", "one frame forward"},
        {Command::StepBack, "Left", "one frame back"},
        {Command::GoToStart, "Home", "t = 0"},
        {Command::GoToEnd, "End", "t = 1"},
        {Command::CycleLoopMode, "L", "loop mode: once, loop, ping-pong"},
        {Command::SpeedUp, "]", "twice as fast"},
        {Command::SlowDown, "[", "half as fast"},
        {Command::SwitchKey, "K", "select the other key (K0 / K1: the one a right-drag turns)"},
        {Command::SwapKeys, "X", "swap the keys"},
        {Command::CopyToKey0, "Shift+1", "copy the selected method's orientation at t into key 0"},
        {Command::CopyToKey1, "Shift+2", "copy the selected method's orientation at t into key 1"},
        {Command::SelectNextMethod, "M", "select the next method shown"},
        {Command::ToggleMatrixLerp, "1", "matrix lerp on / off"},
        {Command::ToggleFixedLerp, "2", "fixed-angle lerp on / off"},
        {Command::ToggleAxisAngleLerp, "3", "axis-angle lerp on / off"},
        {Command::ToggleSlerp, "4", "slerp on / off"},
        {Command::ToggleExpMapLerp, "5", "exponential-map lerp on / off"},
        {Command::ToggleMatrixLerpOrtho, "6", "orthonormalised matrix lerp on / off"},
        {Command::ToggleEulerLerp, "7", "Euler-angle lerp on / off"},
        {Command::ToggleNlerp, "8", "nlerp on / off"},
        {Command::CycleOrder, "O", "next axis order for fixed and Euler lerp"},
        {Command::ToggleLongWay, "W", "slerp and nlerp: shortest or long way"},
        {Command::ToggleGimbalRings, "G", "gimbal rings of the fixed-angle method"},
        {Command::ResetView, "R", "reset the view"},
        {Command::Reset, "Ctrl+R", "reset everything to the scenario or preset opened"},
        {Command::ToggleHelp, "F1", "this help"},
        {Command::Screenshot, "F12",
         "screenshot of the frame without panels (in --screenshot-dir)"},
        {Command::ScreenshotWithPanels, "Shift+F12", "screenshot with the panels"},
        {Command::ExportScenario, "Ctrl+E", "export the current setup as a scenario file"},
        {Command::NextPreset, "P", "next preset"},
        {Command::PreviousPreset, "Shift+P", "previous preset"},
        {Command::ToggleLeftColumn, "F2", "show or hide the left column (the attitude panel)"},
        {Command::ToggleRightColumn, "F3",
         "show or hide the right column (readouts, plots, pipeline)"},
        {Command::LargerPanels,
         "Ctrl+=", "larger panels and text (for a projector; --ui-scale sets it at start)"},
        {Command::SmallerPanels, "Ctrl+-", "smaller panels and text"},
        {Command::Quit, "Escape", "quit (as does closing the window)"},
    };
    return kShortcuts;
}

std::span<const MenuOnlyCommand> menu_only_commands() {
    static constexpr MenuOnlyCommand kMenuOnly[] = {
        {Command::SelectKey0, "the Keys panel's K0 tab (K switches)"},
        {Command::SelectKey1, "the Keys panel's K1 tab (K switches)"},
    };
    return kMenuOnly;
}

// ---- the state ------------------------------------------------------------------

ViewerState::ViewerState() {
    adopt(bundled_comparison());
}

Result<ViewerState> ViewerState::from_scenario(const Scenario& scenario) {
    if (auto complete = check_complete(scenario); !complete) return complete.error();
    ViewerState state;
    state.adopt(scenario);
    return state;
}

void ViewerState::adopt(const Scenario& scenario) {
    if (scenario.roundoff) {
        // Not an interpolation: held beside the keys, which stay.
        roundoff_ = scenario;
        return;
    }
    roundoff_.reset();
    Scenario s = scenario;
    // The viewer shows one t at a time: a grid becomes a row.
    if (s.layout == Layout::Grid) s.layout = Layout::Row;
    const std::vector<double> ts = t_values(scenario);
    opened_t_ = ts.empty() ? 0.5 : ts.front();
    scenario_ = s;
    opened_ = s;
    playback_.pause();
    playback_.set_t(opened_t_);
    selected_key_ = 0;
    reset_editors();
    selected_method_ = scenario_.methods.empty() ? Method::Slerp : scenario_.methods.front();
    if (method_enabled(Method::Slerp)) selected_method_ = Method::Slerp;
    arcball_.reset();
    picked_.reset();
    pending_model_.reset();
}

void ViewerState::set_error(std::string text) {
    message_ = {Message::Level::Error, std::move(text)};
}
void ViewerState::set_info(std::string text) {
    message_ = {Message::Level::Info, std::move(text)};
}

Result<bool> ViewerState::open_scenario_file(const std::string& path) {
    auto loaded = load_scenario_file(path);
    if (loaded)
        if (auto keys = scene::read_animation_keys(loaded.value()); !keys)
            loaded = error(path + ": " + keys.error().message);
    if (!loaded) {
        set_error(loaded.error().message);
        return loaded.error();
    }
    adopt(*loaded);
    preset_name_.clear();
    set_info("opened " + path);
    return true;
}

Result<bool> ViewerState::open_preset(const std::string& name, const std::string& presets_folder) {
    auto loaded = load_preset(name, presets_folder);
    if (loaded)
        if (auto keys = scene::read_animation_keys(loaded.value()); !keys)
            loaded = error(name + ": " + keys.error().message);
    if (!loaded) {
        set_error("preset: " + loaded.error().message);
        return error("preset: " + loaded.error().message);
    }
    adopt(*loaded);
    preset_name_ = name;
    set_info("preset " + name);
    return true;
}

void ViewerState::reset() {
    if (roundoff_) {  // nothing of the round-off scenario is edited
        set_info("reset: the round-off experiment is drawn as it was opened; nothing to reset");
        return;
    }
    const Scenario::Image image =
        scenario_.image;  // the window's size is not the scenario's to reset
    adopt(opened_);
    scenario_.image.width = image.width;
    scenario_.image.height = image.height;
    set_info("reset");
}

void ViewerState::reset_view() {
    scenario_.observer = opened_.observer;
    scenario_.observer_arc = opened_.observer_arc;
}

Scenario ViewerState::exported_scenario() const {
    if (roundoff_) {
        Scenario r = *roundoff_;
        r.image.width = frame_width();
        r.image.height = frame_height();
        return r;
    }
    Scenario s = scenario_;
    s.observer = current_observer();
    s.t = {t()};
    s.frames.reset();
    s.observer_arc.reset();
    s.layout = s.layout == Layout::Single && s.methods.size() + s.curves.size() == 1
                   ? Layout::Single
                   : Layout::Auto;
    // Named after what it shows: once the keys, methods, curves, options or
    // model are no longer the file's or preset's, neither are its name and
    // its description of what to look for.
    const bool edited = !(s.keys == opened_.keys) || s.methods != opened_.methods ||
                        s.curves != opened_.curves || s.order != opened_.order ||
                        s.long_way != opened_.long_way || s.model.path != opened_.model.path;
    if (edited) {
        const std::string from =
            opened_.name.empty() ? std::string("the viewer's start") : opened_.name;
        s.name = (opened_.name.empty() ? std::string("attitude-view") : opened_.name) + "-edited";
        s.description = "Edited in attitude view from " + from +
                        ": its keys, methods or options have changed since, so what it said to "
                        "look for no longer applies.";
    }
    s.observer.fov_axis = cell_fov_axis();
    return s;
}

FovAxis ViewerState::cell_fov_axis() const {
    // The angle of view spans each cell's smaller side, so that the cell
    // sees at least fov_deg both ways whatever the window's shape: a grid
    // preset authored with a vertical angle for wide cells (gimbal-lock: 26
    // degrees) keeps the whole aircraft in the row's tall cells, and a
    // horizontal one stays whole in a wide, low window.
    // A single viewport keeps what its scenario says: the window is then the
    // scenario's own frame, and the export stays the file opened.
    const auto cells = viewport_cells();
    if (cells.size() < 2) return scenario_.observer.fov_axis;
    return scene::smaller_side(cells.front().rect);
}

RoundoffExperiment ViewerState::roundoff_experiment() const {
    return run_roundoff_experiment(roundoff_ ? orbit_setup_for(*roundoff_->roundoff)
                                             : OrbitSetup{});
}

std::string ViewerState::exported_json() const {
    return to_json(exported_scenario());
}

void ViewerState::set_frame_size(int width, int height) {
    scenario_.image.width = std::clamp(width, 16, 8192);
    scenario_.image.height = std::clamp(height, 16, 8192);
}

std::vector<ViewerState::ViewportCell> ViewerState::viewport_cells() const {
    // The layout exported_scenario() has: single when it was single and one
    // method is on, else a row.
    const Layout layout = scenario_.layout == Layout::Single &&
                                  scenario_.methods.size() + scenario_.curves.size() == 1
                              ? Layout::Single
                              : Layout::Auto;
    std::vector<ViewportCell> cells;
    for (const scene::Cell& c : scene::layout_cells(layout, scenario_.methods, {t()}, frame_width(),
                                                    frame_height(), scenario_.curves))
        cells.push_back({c.rect, c.method, c.curve});
    return cells;
}

StageMatrices ViewerState::stages_for(const Rect& viewport, const Mat3& rotation) const {
    scene::FrameSpec spec = scene::frame_spec(exported_scenario(), 0);
    spec.model_radius = model_radius_;
    return scene::stage_matrices(spec, viewport, rotation);
}

int ViewerState::key_count() const {
    return is_sequence() ? static_cast<int>(scenario_.keys.sequence.size()) : 2;
}

const Orientation& ViewerState::key(int index) const {
    const int i = clamped_key(index);
    if (is_sequence()) return scenario_.keys.sequence[static_cast<std::size_t>(i)].key;
    return i == 0 ? *scenario_.keys.from : *scenario_.keys.to;
}

double ViewerState::key_time(int index) const {
    const int i = clamped_key(index);
    return is_sequence() ? scenario_.keys.sequence[static_cast<std::size_t>(i)].time : double(i);
}

double ViewerState::current_time() const {
    return sequence_time(scenario_, t());
}

Sequence ViewerState::sequence() const {
    return Sequence(keyframes(scenario_), options());
}

void ViewerState::write_key(int index, const Orientation& value) {
    const int i = clamped_key(index);
    if (is_sequence()) {
        auto keys = scenario_.keys.sequence;
        keys[static_cast<std::size_t>(i)].key = value;
        set_sequence(scenario_, std::move(keys));
    } else {
        (i == 0 ? scenario_.keys.from : scenario_.keys.to) = value;
    }
}

void ViewerState::reset_editors() {
    playback_.set_seconds_per_pass(is_sequence() ? key_time(key_count() - 1) - key_time(0)
                                                 : Playback::kDefaultSecondsPerPass);
    const auto n = static_cast<std::size_t>(key_count());
    editor_representation_.assign(n, Representation::Fixed);
    editor_order_.assign(n, scenario_.order);
    for (std::size_t k = 0; k < n; ++k) {
        editor_representation_[k] = key(static_cast<int>(k)).representation();
        editor_order_[k] = order_of(key(static_cast<int>(k)), scenario_.order);
    }
    selected_key_ = clamped_key(selected_key_);
}

void ViewerState::select_key(int index) {
    selected_key_ = clamped_key(index);
}

Result<bool> ViewerState::add_key_at_t() {
    const double time = current_time();
    std::vector<Keyframe> keys = keyframes(scenario_);
    const auto at =
        std::find_if(keys.begin(), keys.end(), [&](const Keyframe& k) { return k.time >= time; });
    if (at != keys.end() && at->time == time) {
        const std::string text = "add key: K" + std::to_string(at - keys.begin()) +
                                 " is already at time " + format_number(time) + "; move t first";
        set_error(text);
        return error(text);
    }
    const Interpolated r = sequence().value({Curve::Piecewise, selected_method_}, time);
    // Written in the form of the key before it, so a sequence of fixed-angle
    // keys stays one.
    // (time is after the first key's and before the last one's here.)
    const Orientation& before = (at - 1)->key;
    const Orientation added =
        key_in_representation(r.quat, before.representation(), order_of(before, scenario_.order));
    const auto index = at - keys.begin();
    keys.insert(at, Keyframe{time, added});
    set_sequence(scenario_, std::move(keys));
    reset_editors();
    selected_key_ = static_cast<int>(index);
    set_info("added K" + std::to_string(index) + " at time " + format_number(time) + " (" +
             std::string(method_id(selected_method_)) + " there)");
    return true;
}

Result<bool> ViewerState::delete_key(int index) {
    if (key_count() <= 2) {
        const std::string text = "delete key: a sequence keeps at least two keys";
        set_error(text);
        return error(text);
    }
    const int i = clamped_key(index);
    auto keys = scenario_.keys.sequence;
    keys.erase(keys.begin() + i);
    set_sequence(scenario_, std::move(keys));
    reset_editors();
    selected_key_ = clamped_key(i);
    set_info("deleted K" + std::to_string(i));
    return true;
}

Result<bool> ViewerState::set_key_time_text(int index, std::string_view typed) {
    const auto time = parse_number(typed);
    if (!time) {
        const std::string text =
            "K" + std::to_string(clamped_key(index)) + " time: " + time.error().message;
        set_error(text);
        return error(text);
    }
    return set_key_time(index, *time);
}

Result<bool> ViewerState::set_key_time(int index, double time) {
    const int i = clamped_key(index);
    const auto refuse = [&](const std::string& why) -> Result<bool> {
        const std::string text = "K" + std::to_string(i) + " time: " + why;
        set_error(text);
        return error(text);
    };
    if (!std::isfinite(time)) return refuse("not a finite number");
    std::vector<Keyframe> keys = keyframes(scenario_);
    const auto n = static_cast<int>(keys.size());
    if (i > 0 && !(time > keys[static_cast<std::size_t>(i - 1)].time))
        return refuse(format_number(time) + " is not after K" + std::to_string(i - 1) + "'s " +
                      format_number(keys[static_cast<std::size_t>(i - 1)].time));
    if (i + 1 < n && !(time < keys[static_cast<std::size_t>(i + 1)].time))
        return refuse(format_number(time) + " is not before K" + std::to_string(i + 1) + "'s " +
                      format_number(keys[static_cast<std::size_t>(i + 1)].time));
    if (std::fabs(time) > kMaxKeyTime)
        return refuse(format_number(time) + " is out of range (at most " + shortest(kMaxKeyTime) +
                      " in magnitude)");
    keys[static_cast<std::size_t>(i)].time = time;
    set_sequence(scenario_, std::move(keys));
    playback_.set_seconds_per_pass(key_time(key_count() - 1) - key_time(0));
    return true;
}

bool ViewerState::curve_enabled(Curve c) const {
    return std::find(scenario_.curves.begin(), scenario_.curves.end(), c) != scenario_.curves.end();
}

void ViewerState::set_curve_enabled(Curve c, bool on) {
    // gltf-cubicspline needs the tangents of keys read from a file's channel.
    if (on == curve_enabled(c) || c == Curve::Piecewise ||
        (c == Curve::GltfCubicSpline && scenario_.keys.tangents.empty()))
        return;
    std::vector<Curve> curves;
    for (Curve candidate : kCurves)
        if (candidate == c ? on : curve_enabled(candidate)) curves.push_back(candidate);
    scenario_.curves = curves;
    if (scenario_.layout == Layout::Single && scenario_.methods.size() + curves.size() != 1)
        scenario_.layout = Layout::Row;
}

Representation ViewerState::editor_representation(int index) const {
    return editor_representation_[static_cast<std::size_t>(clamped_key(index))];
}
void ViewerState::set_editor_representation(int index, Representation r) {
    editor_representation_[static_cast<std::size_t>(clamped_key(index))] = r;
}
AxisOrder ViewerState::editor_order(int index) const {
    return editor_order_[static_cast<std::size_t>(clamped_key(index))];
}
void ViewerState::set_editor_order(int index, AxisOrder order) {
    editor_order_[static_cast<std::size_t>(clamped_key(index))] = order;
}

KeyForms ViewerState::key_forms_of(int index) const {
    return key_forms(key(index), editor_order(index));
}

Result<bool> ViewerState::set_key(int index, const Result<Orientation>& value) {
    index = clamped_key(index);
    if (!value) {
        const std::string text = "key " + std::to_string(index) + ": " + value.error().message;
        set_error(text);
        return error(text);
    }
    write_key(index, *value);
    editor_representation_[static_cast<std::size_t>(index)] = value->representation();
    editor_order_[static_cast<std::size_t>(index)] = order_of(*value, editor_order(index));
    return true;
}

void ViewerState::swap_keys() {
    // The orientations in reverse order; a sequence keeps its times.
    if (is_sequence()) {
        auto keys = scenario_.keys.sequence;
        for (std::size_t i = 0, j = keys.size() - 1; i < j; ++i, --j)
            std::swap(keys[i].key, keys[j].key);
        set_sequence(scenario_, std::move(keys));
    } else {
        std::swap(scenario_.keys.from, scenario_.keys.to);
    }
    std::reverse(editor_representation_.begin(), editor_representation_.end());
    std::reverse(editor_order_.begin(), editor_order_.end());
}

Result<bool> ViewerState::copy_interpolated_to_key(Method m, int index) {
    index = clamped_key(index);
    const Interpolated r = sequence().value({Curve::Piecewise, m}, current_time());
    const Orientation& target = key(index);
    const Orientation copied = key_in_representation(r.quat, target.representation(),
                                                     order_of(target, editor_order(index)));
    write_key(index, copied);
    std::string text = std::string(method_id(m)) + " at t = " + three_decimals(t()) +
                       " copied into key " + std::to_string(index);
    if (m == Method::MatrixLerp && !is_rotation(r.matrix, 1e-9)) {
        text += ": matrix lerp's result is not a rotation (det " +
                three_decimals(r.matrix.determinant()) + "), so its nearest rotation was copied";
        if (!r.nearest_rotation_unique) text += " (not unique: the one nearest the identity)";
    }
    set_info(text);
    return true;
}

void ViewerState::begin_arcball(int key_index, const ArcballCircle& ball, const ViewBasis& basis,
                                double mouse_x, double mouse_y) {
    const int k = clamped_key(key_index);
    arcball_ = ArcballDrag{k, key(k), ball, basis, arcball_point(ball, mouse_x, mouse_y)};
}

void ViewerState::update_arcball(double mouse_x, double mouse_y, bool snap) {
    if (!arcball_) return;
    const ArcballDrag& drag = *arcball_;
    Quat q = arcball_world_rotation(drag.basis, drag.start_point,
                                    arcball_point(drag.ball, mouse_x, mouse_y));
    // The snap rounds the drag's own rotation (its angle about its axis), so
    // a snapped drag turns the start key by a whole number of 15-degree steps.
    if (snap) q = snapped_to_step(q, Degrees(kArcballSnapDeg));
    // A world-space rotation applies after the key's own (Eq 2.32).
    const Quat turned = normalized(then(drag.start_key.quat(), q));
    write_key(drag.key_index,
              key_in_representation(turned, drag.start_key.representation(),
                                    order_of(drag.start_key, editor_order(drag.key_index))));
}

void ViewerState::end_arcball() {
    arcball_.reset();
}

void ViewerState::cancel_arcball() {
    if (!arcball_) return;
    write_key(arcball_->key_index, arcball_->start_key);
    arcball_.reset();
}

bool ViewerState::method_enabled(Method m) const {
    return std::find(scenario_.methods.begin(), scenario_.methods.end(), m) !=
           scenario_.methods.end();
}

Result<bool> ViewerState::set_method_enabled(Method m, bool on) {
    if (on == method_enabled(m)) return true;
    std::vector<Method> methods;
    for (Method candidate : kAllMethods)
        if (candidate == m ? on : method_enabled(candidate)) methods.push_back(candidate);
    if (methods.empty()) {
        const std::string text = "methods: at least one method must stay on";
        set_error(text);
        return error(text);
    }
    scenario_.methods = methods;
    if (scenario_.layout == Layout::Single && methods.size() + scenario_.curves.size() != 1)
        scenario_.layout = Layout::Row;
    if (!method_enabled(selected_method_)) selected_method_ = methods.front();
    return true;
}

GimbalRings ViewerState::current_gimbal_rings() const {
    // Fixed-angle lerp on the segment the current time is in.
    const AxisOrder order = scenario_.order;
    const Sequence seq = sequence();
    const double time = current_time();
    const std::size_t i = seq.segment_at(time);
    const auto& keys = seq.keys();
    const double u =
        std::clamp((time - keys[i].time) / (keys[i + 1].time - keys[i].time), 0.0, 1.0);
    return gimbal_rings(fixed_lerp(keys[i].key.fixed(order), keys[i + 1].key.fixed(order), u));
}

std::vector<MethodReadout> ViewerState::readouts() const {
    std::vector<MethodReadout> out;
    const Sequence seq = sequence();
    for (Method m : scenario_.methods)
        out.push_back(sequence_readout({Curve::Piecewise, m}, seq, current_time()));
    for (Curve c : scenario_.curves)
        out.push_back(sequence_readout({c, Method::Slerp}, seq, current_time()));
    return out;
}

std::vector<MethodPlot> ViewerState::plots(int samples) const {
    std::vector<MethodPlot> out;
    const Sequence seq = sequence();
    for (Method m : scenario_.methods)
        out.push_back(sequence_plot({Curve::Piecewise, m}, seq, samples));
    for (Curve c : scenario_.curves)
        out.push_back(sequence_plot({c, Method::Slerp}, seq, samples));
    return out;
}

Scenario::ObserverSettings ViewerState::current_observer() const {
    Scenario::ObserverSettings o = scenario_.observer;
    if (scenario_.observer_arc) {
        // observer_for_frame's arc at a single t value: the current one.
        Scenario at_t = scenario_;
        at_t.t = {t()};
        at_t.frames.reset();
        o.eye = observer_for_frame(at_t, 0).eye;
    }
    return o;
}

void ViewerState::leave_arc() {
    if (!scenario_.observer_arc) return;
    scenario_.observer = current_observer();
    scenario_.observer_arc.reset();
    set_info("observer: left the scenario's arc; the camera is yours");
}

void ViewerState::orbit(double dx_px, double dy_px, int viewport_width, int viewport_height) {
    leave_arc();
    take_navigation(orbited(scenario_.observer, dx_px, dy_px, viewport_width, viewport_height));
}

void ViewerState::take_navigation(const Scenario::ObserverSettings& moved) {
    // A drag or wheel can carry the camera anywhere; a scenario file holds
    // points within kMaxCoordinate, and the export must read back.
    for (const Vec3& p : {moved.eye, moved.coi})
        for (double c : {p.x, p.y, p.z})
            if (!(std::fabs(c) <= kMaxCoordinate)) {
                set_info("observer: the camera stops here (a scenario's points are at most " +
                         shortest(kMaxCoordinate) + " from the origin along each axis)");
                return;
            }
    scenario_.observer = moved;
}

void ViewerState::fix_fitted_angle() {
    if (scenario_.observer.framing != Scenario::ObserverSettings::Framing::Fit) return;
    // The angle the first cell shows, along the side the viewer's angle spans.
    scenario_.observer =
        scene::observer_at_shown_angle(exported_scenario(), model_radius_, cell_fov_axis());
    set_info(
        "observer: a fixed angle of view from here (the one fitted); tick \"fit the model to each "
        "viewport\" to fit again");
}

void ViewerState::pan(double dx_px, double dy_px, int viewport_width, int viewport_height) {
    leave_arc();
    // Fitted, the angle would widen as the model moved off the view axis
    // (fit keeps its sphere in view) and the model would lag the mouse:
    // panning takes the framing in hand, at the angle shown (nothing jumps).
    fix_fitted_angle();
    // Along the axis the frame's angle of view spans (exported_scenario()).
    Scenario::ObserverSettings shown = scenario_.observer;
    shown.fov_axis = cell_fov_axis();
    const Scenario::ObserverSettings moved =
        panned(shown, dx_px, dy_px, viewport_width, viewport_height);
    Scenario::ObserverSettings taken = scenario_.observer;
    taken.eye = moved.eye;
    taken.coi = moved.coi;
    take_navigation(taken);
}

void ViewerState::zoom(double steps) {
    leave_arc();
    // Fitted, the size is the same at any distance, and a wheel that only
    // changed the perspective reads as broken: the wheel takes the size in
    // hand, at the angle shown (nothing jumps), then nearer or farther.
    fix_fitted_angle();
    take_navigation(zoomed(scenario_.observer, steps));
}

Result<bool> ViewerState::set_observer(Vec3 eye, Vec3 coi, Vec3 up) {
    const auto refuse = [&](const std::string& text) -> Result<bool> {
        set_error("observer: " + text);
        return error("observer: " + text);
    };
    // Through the scenario's own fields, so that the panel accepts exactly
    // what a scenario file and --set accept, with their words: what the
    // viewer takes, its export can be read back.
    Scenario edited = scenario_;
    if (edited.observer_arc) {
        edited.observer = current_observer();
        edited.observer_arc.reset();
    }
    const auto numbers = [](Vec3 v) {
        return shortest(v.x) + "," + shortest(v.y) + "," + shortest(v.z);
    };
    const auto ok = apply_overrides(edited, {{"observer.eye", numbers(eye), "EYE"},
                                             {"observer.coi", numbers(coi), "COI"},
                                             {"observer.up", numbers(up), "UP"}});
    if (!ok) return refuse(ok.error().message);
    const auto basis = view_basis(to_observer(edited.observer));
    if (!basis) return refuse("EYE and COI are too close");
    leave_arc();
    scenario_.observer = edited.observer;
    if (basis->degenerate_up) {
        char text[160];
        std::snprintf(
            text, sizeof text,
            "observer: UP is parallel to the view direction; the fallback up (%g, %g, %g) is used",
            basis->up_used.x, basis->up_used.y, basis->up_used.z);
        set_info(text);
    }
    return true;
}

std::optional<ViewBasis> ViewerState::view_basis_now() const {
    return view_basis(to_observer(current_observer()));
}

std::optional<VertexPick> ViewerState::pick(std::span<const Vec3> object_vertices,
                                            std::span<const std::array<std::uint32_t, 3>> triangles,
                                            double mouse_x, double mouse_y) {
    set_pick(std::nullopt);
    for (const ViewportCell& cell : viewport_cells()) {
        const Rect& r = cell.rect;
        if (mouse_x < r.x || mouse_x >= r.x + r.width || mouse_y < r.y || mouse_y >= r.y + r.height)
            continue;
        const SequenceMethod shown = cell.curve ? SequenceMethod{*cell.curve, Method::Slerp}
                                                : SequenceMethod{Curve::Piecewise, cell.method};
        const Interpolated orientation = sequence().value(shown, current_time());
        auto found = pick_vertex(object_vertices, stages_for(r, orientation.matrix), r, mouse_x,
                                 mouse_y, 6.0, triangles);
        if (found) {
            found->method = cell.method;
            found->curve = cell.curve;
            set_pick(found);
        }
        break;
    }
    return picked_;
}

void ViewerState::set_pick(std::optional<VertexPick> pick) {
    picked_ = std::move(pick);
    if (picked_ && picked_->vertex <= std::size_t(std::numeric_limits<int>::max()))
        scenario_.overlays.picked_vertex = static_cast<int>(picked_->vertex);
    else
        scenario_.overlays.picked_vertex.reset();
}

Result<bool> ViewerState::request_model(const std::string& path) {
    namespace fs = std::filesystem;
    const auto refuse = [&](const std::string& why) -> Result<bool> {
        set_error("model: " + path + ": " + why + "; keeping the previous model");
        return error("model: " + path + ": " + why);
    };
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) return refuse("no such file");
    if (!fs::is_regular_file(status)) return refuse("not a regular file");
    const std::string extension = ascii_lower(fs::path(path).extension().string());
    if (extension != ".gltf" && extension != ".glb") return refuse("not a .gltf or .glb file");
    const fs::path absolute = fs::absolute(path, ec);
    pending_model_ = ec ? path : absolute.lexically_normal().string();
    return true;
}

void ViewerState::accept_pending_model() {
    if (!pending_model_) return;
    scenario_.model.path = *pending_model_;
    set_info("opened model " + *pending_model_);
    pending_model_.reset();
    set_pick(std::nullopt);
}

void ViewerState::reject_pending_model(const std::string& message) {
    set_error("model: " + message + "; keeping the previous model");
    pending_model_.reset();
}

Result<bool> ViewerState::run(Command command) {
    const auto toggle = [&](Method m) { return set_method_enabled(m, !method_enabled(m)); };
    switch (command) {
        case Command::TogglePlay:
            playback_.toggle_play();
            return true;
        case Command::StepForward:
            playback_.step_frame(+1);
            return true;
        case Command::StepBack:
            playback_.step_frame(-1);
            return true;
        case Command::GoToStart:
            playback_.set_t(0);
            return true;
        case Command::GoToEnd:
            playback_.set_t(1);
            return true;
        case Command::CycleLoopMode:
            playback_.set_loop_mode(playback_.loop_mode() == LoopMode::Once   ? LoopMode::Loop
                                    : playback_.loop_mode() == LoopMode::Loop ? LoopMode::PingPong
                                                                              : LoopMode::Once);
            return true;
        case Command::SpeedUp:
            playback_.set_speed(2 * playback_.speed());
            return true;
        case Command::SlowDown:
            playback_.set_speed(0.5 * playback_.speed());
            return true;
        case Command::SelectKey0:
            select_key(0);
            return true;
        case Command::SelectKey1:
            select_key(1);
            return true;
        case Command::SwapKeys:
            swap_keys();
            return true;
        case Command::CopyToKey0:
            return copy_interpolated_to_key(selected_method_, 0);
        case Command::CopyToKey1:
            return copy_interpolated_to_key(selected_method_, 1);
        case Command::ToggleLongWay:
            set_long_way(!scenario_.long_way);
            return true;
        case Command::Reset:
            reset();
            return true;
        case Command::ResetView:
            reset_view();
            return true;
        case Command::ToggleGimbalRings:
            scenario_.overlays.gimbal_rings = !scenario_.overlays.gimbal_rings;
            return true;
        case Command::ToggleHelp:
            help_shown_ = !help_shown_;
            return true;
        case Command::SwitchKey:
            select_key((selected_key_ + 1) % key_count());
            return true;
        case Command::ToggleLeftColumn:
            left_column_shown_ = !left_column_shown_;
            return true;
        case Command::ToggleRightColumn:
            right_column_shown_ = !right_column_shown_;
            return true;
        case Command::Screenshot:
        case Command::ScreenshotWithPanels:
        case Command::ExportScenario:
        case Command::NextPreset:
        case Command::PreviousPreset:
        case Command::LargerPanels:
        case Command::SmallerPanels:
        case Command::Quit:
            requests_.push_back(command);
            return true;
        case Command::ToggleMatrixLerp:
            return toggle(Method::MatrixLerp);
        case Command::ToggleFixedLerp:
            return toggle(Method::FixedLerp);
        case Command::ToggleAxisAngleLerp:
            return toggle(Method::AxisAngleLerp);
        case Command::ToggleSlerp:
            return toggle(Method::Slerp);
        case Command::ToggleExpMapLerp:
            return toggle(Method::ExpMapLerp);
        case Command::ToggleMatrixLerpOrtho:
            return toggle(Method::MatrixLerpOrtho);
        case Command::ToggleEulerLerp:
            return toggle(Method::EulerLerp);
        case Command::ToggleNlerp:
            return toggle(Method::Nlerp);
        case Command::CycleOrder: {
            const auto& all = AxisOrder::all();
            const auto it = std::find(all.begin(), all.end(), scenario_.order);
            scenario_.order = it == all.end() || it + 1 == all.end() ? all.front() : *(it + 1);
            return true;
        }
        case Command::SelectNextMethod: {
            const auto& methods = scenario_.methods;
            const auto it = std::find(methods.begin(), methods.end(), selected_method_);
            selected_method_ =
                it == methods.end() || it + 1 == methods.end() ? methods.front() : *(it + 1);
            return true;
        }
    }
    return true;
}

std::optional<Command> ViewerState::take_request() {
    if (requests_.empty()) return std::nullopt;
    const Command oldest = requests_.front();
    requests_.erase(requests_.begin());
    return oldest;
}

}  // namespace attitude::viewer
