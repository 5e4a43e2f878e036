// Sampling keyframe sequences (math/sequence.hpp): a 100-key sequence of
// seeded random keys at 10^6 times, per curve, beside piecewise slerp on the
// same times. Each round times every curve once, in a rotating order, so that
// the machine's drift falls on all of them alike; the table gives the median
// of the rounds and the ratio to piecewise slerp's median. Two figures per
// curve: the orientation alone (Sequence::value, what a renderer needs) and
// the full sample with angular velocity and acceleration (Sequence::sample,
// what `attitude interp` prints). README.md in this folder has a run.
//
//   attitude_bench_sequences [--rounds N] [--samples N] [--keys N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "math/sequence.hpp"

namespace {

using namespace attitude;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
    SequenceMethod method;
    std::vector<double> value_s, sample_s;
};

}  // namespace

int main(int argc, char** argv) {
    int rounds = 5, samples = 1000000, key_count = 100;
    for (int i = 1; i + 1 < argc; i += 2) {
        const int v = std::atoi(argv[i + 1]);
        if (v <= 0) {
            std::fprintf(stderr, "attitude_bench_sequences: %s needs a whole number above 0\n",
                         argv[i]);
            return 2;
        }
        if (!std::strcmp(argv[i], "--rounds"))
            rounds = v;
        else if (!std::strcmp(argv[i], "--samples"))
            samples = v;
        else if (!std::strcmp(argv[i], "--keys"))
            key_count = std::max(2, v);
        else {
            std::fprintf(stderr,
                         "usage: attitude_bench_sequences [--rounds N] [--samples N] [--keys N]\n");
            return 2;
        }
    }
    std::mt19937_64 rng(20261218);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(0.2, 2.0);
    std::vector<Keyframe> keys;
    Quat q = normalized(Quat{normal(rng), normal(rng), normal(rng), normal(rng)});
    double t = 0;
    for (int i = 0; i < key_count; ++i) {
        keys.push_back({t, Orientation(q)});
        t += uniform(rng);
        const Vec3 axis = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
        q = to_quat(AxisAngle{axis, Radians(uniform(rng))}) * q;
    }
    std::vector<double> times(static_cast<std::size_t>(samples));
    std::uniform_real_distribution<double> when(keys.front().time, keys.back().time);
    for (double& x : times)
        x = when(rng);

    const auto build_start = Clock::now();
    const Sequence sequence(keys);
    const double build_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - build_start).count();

    std::vector<Row> rows;
    for (Method m : kFiveMethods)
        rows.push_back({{Curve::Piecewise, m}, {}, {}});
    for (Curve c : kCurves)
        if (c != Curve::GltfCubicSpline) rows.push_back({{c}, {}, {}});
    double sink = 0;
    for (int round = 0; round < rounds; ++round) {
        for (std::size_t k = 0; k < rows.size(); ++k) {
            Row& row = rows[(k + static_cast<std::size_t>(round)) % rows.size()];
            auto start = Clock::now();
            for (double x : times)
                sink += sequence.value(row.method, x).quat.w;
            row.value_s.push_back(std::chrono::duration<double>(Clock::now() - start).count());
            start = Clock::now();
            for (double x : times)
                sink += sequence.sample(row.method, x).angular_velocity.x;
            row.sample_s.push_back(std::chrono::duration<double>(Clock::now() - start).count());
        }
    }
    const double slerp_value = median(rows[3].value_s), slerp_sample = median(rows[3].sample_s);
    std::printf(
        "%d keys, %d sample times, median of %d interleaved rounds; building the sequence (every "
        "curve's "
        "precomputation, the rotation spline's Newton solve: %d iterations) took %.2f ms\n\n",
        key_count, samples, rounds, sequence.spline_iterations(), build_ms);
    std::printf(
        "| method | orientation (s) | vs slerp | with angular velocity and acceleration (s) | vs "
        "slerp | derivatives |\n");
    std::printf("| --- | ---: | ---: | ---: | ---: | --- |\n");
    for (const Row& row : rows) {
        const double v = median(row.value_s), s = median(row.sample_s);
        const bool analytic =
            sequence.sample(row.method, keys[1].time + 0.1).derivative == Derivative::Analytic;
        std::printf("| %s | %.3f | %.2fx | %.3f | %.2fx | %s |\n",
                    std::string(sequence_method_id(row.method)).c_str(), v, v / slerp_value, s,
                    s / slerp_sample, analytic ? "analytic" : "7-point differences");
    }
    std::printf("\n(checksum %.6g)\n", sink);
    return 0;
}
