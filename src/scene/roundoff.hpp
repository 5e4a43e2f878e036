// The round-off frame (chapter section 2.1.8, Figures 2.11 to 2.13): the moon
// orbiting the earth, animated the ways a scenario's roundoff section lists,
// one viewport per way, side by side, planned on the CPU like the
// interpolation frame (scene/frame.hpp).
//
// Each column shows the whole orbit seen from above its plane, and below it a
// close view of the moon, each with:
//   - the earth at the origin (an octahedron of lines) and the exact orbit of
//     the moon's centre (a circle of radius OrbitSetup::orbit_radius);
//   - the moon: the scenario's model, carried through the run as the moon's
//     points (math/roundoff.hpp, run_orbit_states), so that update-matrix's
//     matrix shears and scales it and transform-points scatters its vertices;
//   - a faint ghost of the model at the exact pose;
//   - the moon's ring of sample points (the ones run_orbit measures), joined;
//   - a label with the approach, the precision, the frame count and the
//     measures: drift, ‖MᵀM − I‖_F, coplanarity.
// The errors of a few hundred orbits are far below a pixel, so the moon and
// its ring are drawn with every departure from the exact orbit magnified,
// except the moon's place along the orbit (see RoundoffDrawing below).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.hpp"
#include "math/roundoff.hpp"
#include "model/mesh.hpp"
#include "scene/frame.hpp"
#include "scene/plan.hpp"

namespace attitude::scene {

// An approach in words, for labels and plots: "transform points",
// "update matrix", "rebuild from angle".
std::string_view approach_words(OrbitApproach approach);

// The experiment's setup for a scenario's roundoff section, run up to
// `frames` simulated frames.
OrbitSetup roundoff_setup(const Scenario::Roundoff& r, long frames);

// The moon as the experiment carries it: the model's vertices turned so that
// the nose (+z) points along the orbit (+y at the start, (r, 0, 0)) and the
// top (+y) away from the orbit's plane (+z), scaled by the moon's radius.
// Point 0 is the moon's centre (the object origin), the vertices follow.
struct MoonModel {
    std::vector<Vec3> points;  // object space, around the moon's centre
    struct Triangle {
        std::uint32_t a, b, c;  // into points
        Color color;            // linear base colour
    };
    std::vector<Triangle> triangles;
};
MoonModel moon_model(const model::Model& model, double moon_radius);

// The run of every approach of a scenario, at every image's frame count
// (roundoff_frames), in the scenario's precision.
struct RoundoffRun {
    std::vector<long> at_frames;                  // per image
    std::vector<OrbitApproach> approaches;        // per viewport
    std::vector<std::vector<OrbitState>> states;  // [approach][image]
};
// Errors (the message names the field): a model too large for the frame count.
Result<RoundoffRun> run_roundoff(const Scenario& scenario, const MoonModel& moon);

// The label of one viewport, e.g.
//   update matrix, float
//   1e5 frames (277.8 orbits)
//   drift 1.5e-02  |MtM-I| 4.2e-03
//   off-plane 8.1e-07
// (transform-points has no matrix and says so).
std::string roundoff_label(OrbitApproach approach, const Scenario::Roundoff& r,
                           const OrbitState& state);

// One line per approach for stdout, with the numbers at full precision:
//   round-off update-matrix float frame 100000: drift 1.517292e-02 ...
std::string roundoff_report_line(OrbitApproach approach, const Scenario::Roundoff& r,
                                 const OrbitState& state);

// Where the moon's points are drawn. With phi the angle of the moon's actual
// centre about the earth, G(p) = Rz(phi) (p + (r, 0, 0)) is the rigid moon on
// the exact orbit at the moon's actual place along it; a point whose run put
// it at W is drawn at G(p) + magnify (W - G(p)). So the approach's error
// across the orbit, in size and in shape is drawn `magnify` times larger,
// while the error along the orbit (rebuild-from-angle's drifting angle) is
// drawn as it is; with magnify 1 every point is where the run put it.
struct RoundoffDrawing {
    std::vector<Vec3> moon, ring;  // drawn positions of MoonModel::points and of the ring
};
RoundoffDrawing roundoff_drawing(const OrbitSetup& setup, const MoonModel& moon,
                                 const OrbitState& state, double magnify);

// The plan of image `image` (< run.at_frames.size()) of a round-off
// scenario at width x height pixels: per approach a column with the whole
// orbit above and a close view of the moon below, then the insets' frames
// and the labels. `run` and `moon` are what run_roundoff and moon_model made
// for this scenario and model.
Plan plan_roundoff(const Scenario& scenario, const RoundoffRun& run, const MoonModel& moon,
                   std::size_t image, int width, int height);

}  // namespace attitude::scene
