// attitude pipeline: the display pipeline of SPEC section 2 on the CPU, in
// double precision, for an observer, a view volume and some world points.
#include <cmath>
#include <ostream>

#include "cli/commands.hpp"
#include "core/numbers.hpp"
#include "math/pipeline.hpp"

namespace attitude::cli {

namespace {

Result<Vec3> vec3_arg(const std::string& name, const std::string& text) {
    auto list = parse_number_list(text, 3);
    if (!list) return error(name + " '" + text + "': " + list.error().message);
    return Vec3{(*list)[0], (*list)[1], (*list)[2]};
}

Result<double> number_arg(const std::string& name, const std::string& text) {
    auto v = parse_number(text);
    if (!v) return error(name + " '" + text + "': " + v.error().message);
    return *v;
}

Result<Viewport> size_arg(const std::string& text) {
    const size_t x = text.find_first_of("xX");
    const auto bad = [&](const std::string& why) { return error("--size '" + text + "': " + why); };
    if (x == std::string::npos) return bad("expected WIDTHxHEIGHT, e.g. 1280x720");
    long dims[2] = {0, 0};
    const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
    for (int k = 0; k < 2; ++k) {
        const std::string& p = parts[k];
        if (p.empty() || p.size() > 6 || p.find_first_not_of("0123456789") != std::string::npos)
            return bad("expected WIDTHxHEIGHT with whole numbers, e.g. 1280x720");
        dims[k] = std::stol(p);
        if (dims[k] < 1 || dims[k] > 65536) return bad("each side must be 1 to 65536 pixels");
    }
    return Viewport{static_cast<int>(dims[0]), static_cast<int>(dims[1])};
}

struct Setup {
    Observer observer;
    ViewBasis basis;
    Perspective perspective;
    Viewport viewport;
    StageMatrices stages;
    std::vector<Vec3> points;
    std::optional<double> tilt_deg;
};

Result<Setup> setup_from(const PipelineArgs& a) {
    Setup s;
    auto eye = vec3_arg("--eye", a.eye);
    if (!eye) return eye.error();
    auto coi = vec3_arg("--coi", a.coi);
    if (!coi) return coi.error();
    s.observer.eye = *eye;
    s.observer.coi = *coi;
    if (a.tilt_given && a.up_given)
        return error("--up and --tilt: give one or the other, not both");
    if (a.tilt_given) {
        auto tilt = number_arg("--tilt", a.tilt);
        if (!tilt) return tilt.error();
        if (std::fabs(*tilt) > 1e6) return error("--tilt '" + a.tilt + "': out of range");
        s.tilt_deg = *tilt;
        s.observer.up = HeadTilt{Radians(Degrees(*tilt))};
    } else if (a.up_given) {
        auto up = vec3_arg("--up", a.up);
        if (!up) return up.error();
        if (!unit_vector(*up)) return error("--up '" + a.up + "': the up hint is zero");
        s.observer.up = UpHint{*up};
    }
    if (*eye == *coi)
        return error("--eye and --coi are the same point, so there is no view direction");
    if (!is_finite(*coi - *eye))
        return error("--eye and --coi are too far apart to compute in double precision");
    auto basis = view_basis(s.observer);
    if (!basis) return error("--eye, --coi, --up: the observer's frame cannot be computed");
    s.basis = *basis;

    auto fov = number_arg("--fov", a.fov);
    if (!fov) return fov.error();
    if (!(*fov > 0 && *fov < 180))
        return error("--fov '" + a.fov + "': the angle of view must be in (0, 180) degrees");
    if (a.fov_axis == "vertical")
        s.perspective.axis = FovAxis::Vertical;
    else if (a.fov_axis == "horizontal")
        s.perspective.axis = FovAxis::Horizontal;
    else
        return error("--fov-axis '" + a.fov_axis + "': expected vertical or horizontal");
    s.perspective.angle_of_view = Radians(Degrees(*fov));

    auto near = number_arg("--near", a.near);
    if (!near) return near.error();
    auto far = number_arg("--far", a.far);
    if (!far) return far.error();
    if (!(*near > 0)) return error("--near '" + a.near + "': must be greater than 0");
    if (!(*far > *near)) return error("--far '" + a.far + "': must be greater than --near");
    if (!std::isfinite(*far / (*far - *near)))
        return error("--near, --far: too close together to compute the depth mapping");
    s.perspective.near = *near;
    s.perspective.far = *far;

    auto viewport = size_arg(a.size);
    if (!viewport) return viewport.error();
    s.viewport = *viewport;
    s.perspective.aspect = static_cast<double>(viewport->width) / viewport->height;

    for (const std::string& p : a.points) {
        auto v = vec3_arg("--point", p);
        if (!v) return v.error();
        s.points.push_back(*v);
    }
    s.stages.world_to_eye = world_to_eye(s.basis, *eye);
    s.stages.eye_to_clip = eye_to_clip(s.perspective);
    return s;
}

Json optional_json(const std::optional<Vec3>& v) {
    return v ? to_json(*v) : Json(nullptr);
}

}  // namespace

CLI::App* add_pipeline_command(CLI::App& app, PipelineArgs& a) {
    CLI::App* sub = app.add_subcommand(
        "pipeline",
        "Run the display pipeline (world, eye, clip, NDC, screen) on the CPU for some points.");
    sub->add_option("--eye", a.eye, "observer position X,Y,Z")->required();
    sub->add_option("--coi", a.coi, "centre of interest X,Y,Z")->required();
    sub->add_option("--up", a.up, "up hint X,Y,Z (default 0,1,0)")->each([&a](const std::string&) {
        a.up_given = true;
    });
    sub->add_option("--tilt", a.tilt,
                    "head tilt in degrees about the view direction, instead of --up")
        ->each([&a](const std::string&) { a.tilt_given = true; });
    sub->add_option("--fov", a.fov, "full angle of view in degrees, in (0, 180)")->required();
    sub->add_option("--fov-axis", a.fov_axis, "vertical or horizontal")->capture_default_str();
    sub->add_option("--near", a.near, "near clipping distance, > 0")->required();
    sub->add_option("--far", a.far, "far clipping distance, > near")->required();
    sub->add_option("--size", a.size, "image size WIDTHxHEIGHT in pixels")->required();
    sub->add_option("--point", a.points,
                    "world-space point X,Y,Z (repeat; use --point=-1,0,2 for a leading minus)");
    sub->add_flag("--json", a.json, "print one JSON object (docs/cli.md)");
    return sub;
}

int run_pipeline(const PipelineArgs& a, std::ostream& out, std::ostream& err) {
    auto setup = setup_from(a);
    if (!setup) return print_error(err, setup.error().message), kExitBadInput;
    const Setup& s = *setup;
    const Mat4 screen = image_to_screen(s.viewport);

    std::vector<PipelinePoint> results;
    for (Vec3 p : s.points)
        results.push_back(attitude::run_pipeline(s.stages, s.viewport, p));

    if (a.json) {
        Json j;
        j["eye"] = to_json(s.observer.eye);
        j["coi"] = to_json(s.observer.coi);
        j["up"] = to_json(s.basis.up_used);
        j["tilt_deg"] = s.tilt_deg ? Json(*s.tilt_deg) : Json(nullptr);
        j["fov_deg"] = Degrees(s.perspective.angle_of_view).value;
        j["fov_axis"] = s.perspective.axis == FovAxis::Vertical ? "vertical" : "horizontal";
        j["near"] = s.perspective.near;
        j["far"] = s.perspective.far;
        j["size"] = Json::array({s.viewport.width, s.viewport.height});
        j["aspect"] = s.perspective.aspect;
        j["u"] = to_json(s.basis.u);
        j["v"] = to_json(s.basis.v);
        j["w"] = to_json(s.basis.w);
        j["degenerate_up"] = s.basis.degenerate_up;
        j["world_to_eye"] = to_json(s.stages.world_to_eye);
        j["perspective"] = to_json(s.stages.eye_to_clip);
        j["image_to_screen"] = to_json(screen);
        Json points = Json::array();
        for (const PipelinePoint& p : results) {
            Json q;
            q["world"] = to_json(p.world);
            q["eye"] = to_json(p.eye);
            q["clip"] = to_json(p.clip);
            q["ndc"] = optional_json(p.ndc);
            q["screen"] = optional_json(p.screen);
            q["inside"] = p.inside;
            points.push_back(std::move(q));
        }
        j["points"] = std::move(points);
        if (!write_json(out, std::move(j)))
            return print_error(err, "internal error: a result is not a finite number"),
                   kExitFailure;
        return kExitOk;
    }

    out << "observer  EYE " << vec_text(s.observer.eye) << "  COI " << vec_text(s.observer.coi)
        << "\n";
    if (s.tilt_deg)
        out << "          tilt " << fixed(*s.tilt_deg, 0, 3) << " deg\n";
    else
        out << "          UP  " << vec_text(s.basis.up_used)
            << (s.basis.degenerate_up
                    ? "  (fallback: the given up hint is parallel to the view direction)"
                    : "")
            << "\n";
    out << "  u " << vec_text(s.basis.u, 6) << "\n  v " << vec_text(s.basis.v, 6) << "\n  w "
        << vec_text(s.basis.w, 6) << "\n\n";
    out << "world to eye (rows u, v, w after translating EYE to the origin)\n";
    print_matrix(out, "  ", s.stages.world_to_eye);
    out << "perspective (clip w = z_eye tan(half angle of view))\n";
    print_matrix(out, "  ", s.stages.eye_to_clip);
    out << "image to screen (" << s.viewport.width << "x" << s.viewport.height << ", y down)\n";
    print_matrix(out, "  ", screen);
    for (const PipelinePoint& p : results) {
        out << "\npoint " << vec_text(p.world)
            << (p.inside ? "  inside the view volume" : "  outside the view volume") << "\n";
        out << "  eye    " << vec_text(p.eye) << "\n";
        out << "  clip   " << vec_text(p.clip.xyz()) << "  w " << fixed(p.clip.w, 0, 4) << "\n";
        if (p.ndc) {
            out << "  ndc    " << vec_text(*p.ndc) << "\n";
            out << "  screen " << vec_text(*p.screen) << "  (pixels, depth)\n";
        } else {
            out << "  at or behind the observer (clip w <= 0): no projection\n";
        }
    }
    return kExitOk;
}

}  // namespace attitude::cli
