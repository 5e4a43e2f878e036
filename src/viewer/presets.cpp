// The viewer's preset menu: a paragraph per preset on what to look for, and the
// moon round-off experiment (chapter section 2.1.8) as plot data.
#include <algorithm>

#include "scene/roundoff.hpp"
#include "viewer/viewer_state.hpp"

namespace attitude::viewer {

const std::vector<PresetGuide>& preset_guides() {
    static const std::vector<PresetGuide> kGuides = {
        {"gimbal-lock", "Gimbal lock (fixed xyz 0, 90, 0)",
         "The first key has its middle angle at 90 degrees, which lines the first and the last "
         "turn up on the "
         "same world line: one of the three numbers no longer does anything new. The second key is "
         "the first "
         "one rolled 45 degrees about the nose. Turn on the gimbal rings and scrub t near 0: the "
         "outer and the "
         "inner ring lie in one plane. Then watch the nose-tip path: slerp holds the nose still "
         "and only rolls, "
         "while fixed-angle lerp, which blends the three numbers, lets the nose swing away from +x "
         "and come "
         "back. Matrix lerp keeps the nose but its determinant dips below 1 (the aircraft "
         "shrinks).",
         false},
        {"matrix-nonsense", "Matrix lerp is not a rotation (+90 to -90 about y)",
         "The keys are half a turn apart about y, so every true rotation method passes through the "
         "identity at "
         "t = 0.5, nose along +z. Matrix lerp averages the entries instead: the x and z columns "
         "cancel, the "
         "aircraft flattens to a sliver, and the determinant readout and plot fall to 0 at the "
         "middle. Play it "
         "and watch the determinant plot's dip, and compare the orthonormality error with the "
         "other methods, "
         "which stays at rounding level. Then turn on the orthonormalised matrix lerp: it is a "
         "rotation at "
         "every t, but it holds the first key until halfway, passes through the identity at "
         "exactly t = 0.5 "
         "and snaps to the second key; repairing the result afterwards cannot bring back the "
         "motion.",
         false},
        {"aircraft-placement", "Placing the aircraft by direction cosines",
         "The second key is built from where the nose should point, (3, -4, 5), with the up kept "
         "in the plane "
         "of that direction and world y, so the wings stay level. Open key 1's editor in the look "
         "form and "
         "then in fixed angles: the same orientation is about 34.5 degrees about x and 31 about y, "
         "no roll. "
         "Halfway, axis-angle, slerp and the exponential map land on exactly the same orientation, "
         "because "
         "from the identity each of them is a single turn about one fixed axis; fixed-angle lerp "
         "misses them "
         "by a couple of degrees (see the angle-from-slerp readout), and matrix lerp shrinks the "
         "model.",
         false},
        {"up-vector-flip", "The up vector flips over the top",
         "The up hint stays world y while the observer travels on an arc over the centre of "
         "interest as t "
         "goes from 0 to 1 (the aircraft yaws a quarter turn meanwhile). Step through t and watch "
         "u, v and w "
         "in the pipeline panel: as the view direction nears the up hint, u and v turn faster and "
         "faster, "
         "and once the observer is past the top they point the other way, so the picture turns "
         "upside down "
         "and the red wing jumps to the other side although the observer moved only a little. "
         "Typing an UP "
         "parallel to the view direction shows the fallback the pipeline uses there instead.",
         false},
        {"sequence-loop", "Four keys: kinks and smooth curves",
         "Four keys one second apart: level, nose along +x (the fixed angles in gimbal lock), nose "
         "straight up, "
         "level again. The yellow nose path runs over the whole sequence and the cyan crosses mark "
         "the keys. "
         "Piecewise slerp draws a spherical triangle with corners at the keys; bezier-slerp, squad "
         "and the "
         "rotation spline round them. Open the plots: slerp's angular speed is flat on each "
         "segment and jumps "
         "at the keys (90, 120, 90 degrees per second), bezier-slerp and squad are continuous "
         "there (C1), and "
         "the rotation spline also has no corner in its speed (C2). Drag a key on the timeline to "
         "space the "
         "keys unevenly: bezier-slerp and squad then jump in speed at the key (their tangent keeps "
         "its "
         "direction but not its length), while the spline stays smooth.",
         false},
        {"euler-wobble", "Curves on Euler angles wobble",
         "Four keys written as fixed xyz angles near the lock. The last two are only 45 degrees "
         "apart as "
         "rotations, but their first and third angles differ by 170 degrees each. Play the last "
         "second: "
         "fixed-angle lerp and the per-channel Catmull-Rom curve follow the numbers and swing the "
         "aircraft "
         "away from the short turn, up to 25 degrees from the rotation spline and at twice its "
         "angular "
         "speed (see the speed plot), while slerp and the spline take the short way. This is what "
         "animation "
         "curves on rotation channels do near gimbal lock.",
         false},
        {"hemisphere-flip", "A full turn in quarter turns: quaternion signs",
         "A full turn about y keyed every 90 degrees, the 270-degree key written as -90. As "
         "written, the "
         "quaternions of the 180 and the -90 key are in opposite hemispheres, so a curve that took "
         "them as "
         "they are would turn back. The quaternion methods first give each key the sign nearer the "
         "one before, "
         "so slerp, squad and the rotation spline turn on at 90 degrees per second. Axis-angle "
         "interpolation "
         "lerps the written angles from 180 down to -90 and turns back through 0, three times as "
         "fast: watch "
         "its viewport between 2 and 3 seconds, and its speed plot.",
         false},
        {std::string(kRoundoffPresetName), "The moon and accumulated round-off",
         "A moon circles the earth frame after frame, animated three ways: turning its world-space "
         "points by "
         "a small rotation every frame, multiplying the object-to-world matrix by that rotation "
         "every frame, "
         "or adding to an angle and building the matrix afresh. The plots show, over the frames, "
         "how far the "
         "points are from the exact orbit, how far the moon's ring of points leaves its plane, and "
         "how far "
         "the matrix in use is from orthonormal, in float and in double. Look for the first two "
         "approaches "
         "slowly changing the moon's size and leaving the circle, with only the first also "
         "scattering the "
         "points off their plane (a matrix product keeps planes flat); for the rebuilt matrix "
         "staying rigid "
         "while its accumulated float angle runs ahead of the exact one, so it drifts along the "
         "orbit; for "
         "the per-frame orthonormalisation holding the updated matrix rigid; and for double "
         "shrinking every "
         "one of these errors by many orders of magnitude.",
         true},
    };
    return kGuides;
}

const PresetGuide* find_preset_guide(std::string_view name) {
    const auto& guides = preset_guides();
    const auto it = std::find_if(guides.begin(), guides.end(),
                                 [&](const PresetGuide& g) { return g.name == name; });
    return it == guides.end() ? nullptr : &*it;
}

OrbitSetup orbit_setup_for(const Scenario::Roundoff& roundoff) {
    OrbitSetup setup;
    setup.frames = std::max(1L, roundoff.frames);
    setup.frames_per_orbit = roundoff.frames_per_orbit;
    setup.sample_every = static_cast<int>(std::max(1L, setup.frames / 100));
    return setup;
}

RoundoffExperiment run_roundoff_experiment(const OrbitSetup& setup) {
    RoundoffExperiment out;
    out.setup = setup;
    out.setup.orthonormalize_each_frame = false;
    const auto add = [&](OrbitApproach approach, bool single, bool orthonormalize) {
        OrbitSetup s = out.setup;
        s.orthonormalize_each_frame = orthonormalize;
        RoundoffSeries series;
        series.approach = approach;
        series.single_precision = single;
        series.orthonormalized = orthonormalize;
        series.label = std::string(scene::approach_words(approach)) +
                       (single ? ", float" : ", double") +
                       (orthonormalize ? ", orthonormalised" : "");
        series.samples = single ? run_orbit<float>(approach, s) : run_orbit<double>(approach, s);
        out.series.push_back(std::move(series));
    };
    for (bool single : {true, false}) {
        add(OrbitApproach::TransformPoints, single, false);
        add(OrbitApproach::UpdateMatrix, single, false);
        add(OrbitApproach::UpdateMatrix, single, true);
        add(OrbitApproach::RebuildFromAngle, single, false);
    }
    return out;
}

}  // namespace attitude::viewer
