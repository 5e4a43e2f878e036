// attitude info: what a viewer would draw from a glTF file (SPEC section 6).
#include <ostream>

#include "cli/commands.hpp"
#include "model/gltf_loader.hpp"

namespace attitude::cli {

namespace {
Json vec_json(Vec3 v) {
    return Json::array({v.x, v.y, v.z});
}
Json rgba_json(const model::Vec4f& c) {
    return Json::array({static_cast<double>(c[0]), static_cast<double>(c[1]),
                        static_cast<double>(c[2]), static_cast<double>(c[3])});
}
}  // namespace

CLI::App* add_info_command(CLI::App& app, InfoArgs& a) {
    CLI::App* sub = app.add_subcommand(
        "info", "Load a glTF model (.gltf or .glb) and describe what would be drawn.");
    sub->add_option("MODEL", a.model, "the .gltf or .glb file")->required();
    sub->add_option("--scene", a.scene,
                    "the scene to draw (default: the file's default scene, else 0)")
        ->each([&a](const std::string&) { a.scene_given = true; });
    sub->add_flag("--fit", a.fit,
                  "report the bounds after fitting into [-1, 1] around the centre (the chapter's "
                  "object space)");
    sub->add_option("--limit", a.limits,
                    "override a loader limit, NAME=VALUE (repeat): file_bytes buffer_bytes "
                    "total_bytes vertices "
                    "indices image_pixels image_side json_depth node_depth instances "
                    "animation_keys (docs/models.md)");
    sub->add_flag("--json", a.json, "print one JSON object");
    return sub;
}

int run_info(const InfoArgs& a, std::ostream& out, std::ostream& err) {
    model::LoadOptions options;
    for (const std::string& l : a.limits) {
        auto r = model::set_limit(options.limits, l);
        if (!r) return print_error(err, "--limit " + r.error().message), kExitBadInput;
    }
    if (a.scene_given) {
        if (a.scene < 0)
            return print_error(err, "--scene " + std::to_string(a.scene) + ": must be 0 or more"),
                   kExitBadInput;
        options.scene = a.scene;
    }
    options.placement = a.fit ? ModelPlacement::Fit : ModelPlacement::AsAuthored;
    auto loaded = model::load_gltf(a.model, options);
    if (!loaded) return print_error(err, loaded.error().message), kExitBadInput;
    const model::Model& m = *loaded;

    if (a.json) {
        Json j;
        j["path"] = m.path;
        j["scene"] = m.scene >= 0 ? Json(m.scene) : Json(nullptr);
        j["nodes"] = m.node_count;
        j["meshes"] = m.mesh_count;
        j["primitives"] = m.primitives.size();
        j["vertices"] = m.vertex_count();
        j["triangles"] = m.triangle_count();
        j["fitted"] = a.fit;
        j["bounds"] = {{"min", vec_json(m.bounds.min)},
                       {"max", vec_json(m.bounds.max)},
                       {"size", vec_json(m.bounds.size())}};
        j["authored_bounds"] = {{"min", vec_json(m.authored_bounds.min)},
                                {"max", vec_json(m.authored_bounds.max)}};
        Json mats = Json::array();
        for (const auto& mat : m.materials)
            mats.push_back({{"name", mat.name},
                            {"base_color", rgba_json(mat.base_color)},
                            {"texture", mat.base_color_texture >= 0 ? Json(mat.base_color_texture)
                                                                    : Json(nullptr)},
                            {"double_sided", mat.double_sided}});
        j["materials"] = std::move(mats);
        Json texs = Json::array();
        for (const auto& t : m.textures)
            texs.push_back({{"name", t.name}, {"width", t.width}, {"height", t.height}});
        j["textures"] = std::move(texs);
        Json prims = Json::array();
        for (const auto& p : m.primitives)
            prims.push_back({{"source", p.source},
                             {"material", p.material >= 0 ? Json(p.material) : Json(nullptr)},
                             {"vertices", p.positions.size()},
                             {"triangles", p.indices.size() / 3},
                             {"colors", !p.colors.empty()},
                             {"texcoords", !p.texcoords.empty()}});
        j["primitive_list"] = std::move(prims);
        Json anims = Json::array();
        for (const auto& an : m.animations) {
            Json rotations = Json::array();
            for (const auto& r : an.rotations)
                rotations.push_back({{"source", r.source},
                                     {"node", r.node},
                                     {"node_name", r.node_name},
                                     {"interpolation", r.interpolation},
                                     {"keys", r.times.size()},
                                     {"start", r.times.front()},
                                     {"end", r.times.back()}});
            anims.push_back({{"name", an.name},
                             {"rotation_channels", std::move(rotations)},
                             {"other_channels", an.other_channels}});
        }
        j["animations"] = std::move(anims);
        j["warnings"] = m.warnings;
        if (!write_json(out, std::move(j)))
            return print_error(err, "internal error: a result is not a finite number"),
                   kExitFailure;
        return kExitOk;
    }

    out << m.path << "\n";
    out << "  scene " << (m.scene >= 0 ? std::to_string(m.scene) : std::string("(none)")) << ": "
        << m.node_count << " nodes, " << m.mesh_count << " meshes, " << m.primitives.size()
        << " primitives, " << m.vertex_count() << " vertices, " << m.triangle_count()
        << " triangles\n";
    out << "  bounds" << (a.fit ? " (fitted into [-1, 1])" : "") << "  min "
        << vec_text(m.bounds.min) << "  max " << vec_text(m.bounds.max) << "  size "
        << vec_text(m.bounds.size()) << "\n";
    out << "  materials: " << m.materials.size() << "\n";
    for (std::size_t i = 0; i < m.materials.size(); ++i) {
        const auto& mat = m.materials[i];
        out << "    [" << i << "] " << (mat.name.empty() ? "(unnamed)" : mat.name)
            << "  base colour (" << fixed(static_cast<double>(mat.base_color[0]), 0, 3) << ", "
            << fixed(static_cast<double>(mat.base_color[1]), 0, 3) << ", "
            << fixed(static_cast<double>(mat.base_color[2]), 0, 3) << ", "
            << fixed(static_cast<double>(mat.base_color[3]), 0, 3) << ")"
            << (mat.base_color_texture >= 0 ? "  texture " + std::to_string(mat.base_color_texture)
                                            : std::string())
            << (mat.double_sided ? "  double-sided" : "") << "\n";
    }
    out << "  textures: " << m.textures.size() << "\n";
    for (std::size_t i = 0; i < m.textures.size(); ++i)
        out << "    [" << i << "] "
            << (m.textures[i].name.empty() ? "(unnamed)" : m.textures[i].name) << "  "
            << m.textures[i].width << "x" << m.textures[i].height << "\n";
    out << "  animations: " << m.animations.size() << "\n";
    for (std::size_t i = 0; i < m.animations.size(); ++i) {
        const auto& an = m.animations[i];
        out << "    [" << i << "] " << (an.name.empty() ? "(unnamed)" : an.name) << "  "
            << an.rotations.size() << " rotation channel" << (an.rotations.size() == 1 ? "" : "s");
        if (an.other_channels > 0)
            out << ", " << an.other_channels << " other (translation, scale, weights: not read)";
        out << "\n";
        for (std::size_t k = 0; k < an.rotations.size(); ++k) {
            const auto& r = an.rotations[k];
            out << "      rotation " << k << ": node " << r.node
                << (r.node_name.empty() ? "" : " \"" + r.node_name + "\"") << ", "
                << r.interpolation << ", " << r.times.size() << " key"
                << (r.times.size() == 1 ? "" : "s") << " from " << shortest(r.times.front())
                << " to " << shortest(r.times.back()) << " s  (" << r.source
                << "; attitude interp --model " << m.path << " --animation " << i << ":" << r.node
                << ")\n";
        }
    }
    out << "  warnings: " << (m.warnings.empty() ? "none" : std::to_string(m.warnings.size()))
        << "\n";
    for (const auto& w : m.warnings)
        out << "    " << w << "\n";
    return kExitOk;
}

}  // namespace attitude::cli
