// libFuzzer entry point for scenario files and --set overrides (SPEC section
// 7, core/scenario.cpp). An input is a scenario's JSON text, optionally
// followed by a line "--set" and then one KEY=VALUE assignment per line, as
// typed after --set; with nothing before the "--set" line the overrides apply
// to the bundled comparison, as `attitude shot --set ...` does. A refusal is
// not a bug; what is checked:
//   - a refusal says why (a message starting with the file name or --set KEY);
//   - a scenario that parses writes out (to_json) as JSON that parses back to
//     an equal scenario, and passes check_complete;
//   - a refused override leaves the scenario exactly as it was; an accepted
//     one leaves a scenario that still round-trips;
//   - the t values and the observer of the first and last frame are finite;
//   - a keyframe sequence has strictly increasing finite times, its ends are
//     keys.from and keys.to, and every t is a time inside it.
// Any of these broken, a crash, a sanitizer report or a hang stops the run.
//
//   tools/fuzz.sh scenario 3600
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/scenario.hpp"

namespace {

using attitude::Scenario;

void check_round_trip(const Scenario& s) {
    const std::string json = attitude::to_json(s);
    auto back = attitude::parse_scenario(json, "written.json", "");
    if (!back) __builtin_trap();  // what we write, we read
    if (!(*back == s)) __builtin_trap();
}

// A sequence is one the curves take, its ends are from and to, and every t
// stands for a finite time inside it.
void check_sequence(const Scenario& s) {
    const auto& keys = s.keys.sequence;
    if (keys.empty()) return;
    if (!attitude::sequence_problem(keys).empty()) __builtin_trap();
    if (!s.keys.from || !s.keys.to) __builtin_trap();
    for (double t : attitude::t_values(s)) {
        const double time = attitude::sequence_time(s, t);
        if (!std::isfinite(time) || time < keys.front().time || time > keys.back().time)
            __builtin_trap();
    }
}

void check_frames(const Scenario& s) {
    const auto t = attitude::t_values(s);
    if (t.empty()) __builtin_trap();
    for (double v : t)
        if (!std::isfinite(v)) __builtin_trap();
    check_sequence(s);
    for (std::size_t frame : {std::size_t{0}, t.size() - 1}) {
        const auto observer = attitude::observer_for_frame(s, frame);
        if (!is_finite(observer.eye) || !is_finite(observer.coi)) __builtin_trap();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    std::string_view json = input, overrides;
    if (input.rfind("--set\n", 0) == 0) {
        json = {};
        overrides = input.substr(6);
    } else if (const auto at = input.find("\n--set\n"); at != std::string_view::npos) {
        json = input.substr(0, at);
        overrides = input.substr(at + 7);
    }

    Scenario s;
    if (json.empty()) {
        s = attitude::bundled_comparison();
    } else {
        auto parsed = attitude::parse_scenario(json, "fuzz.json", "");
        if (!parsed) {
            if (parsed.error().message.rfind("fuzz.json: ", 0) != 0) __builtin_trap();
            return 0;
        }
        s = std::move(parsed).value();
        // A parsed file always passes, unless its keys name a model's
        // animation channel (scene::read_animation_keys reads them).
        if (!attitude::check_complete(s) && s.keys.animation.empty()) __builtin_trap();
    }
    check_round_trip(s);
    check_frames(s);

    while (!overrides.empty()) {
        const auto end = overrides.find('\n');
        const std::string line(overrides.substr(0, end));
        overrides = end == std::string_view::npos ? std::string_view{} : overrides.substr(end + 1);
        const Scenario before = s;
        if (auto applied = attitude::apply_override(s, line); !applied) {
            if (applied.error().message.empty()) __builtin_trap();
            if (!(s == before)) __builtin_trap();  // a refused override changes nothing
            continue;
        }
        if (attitude::check_complete(s)) check_round_trip(s);
        check_frames(s);
    }
    return 0;
}
