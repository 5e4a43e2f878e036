// t and how it moves.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "viewer/viewer_state.hpp"

namespace attitude::viewer {
namespace {

constexpr double kPass = Playback::kDefaultSecondsPerPass;  // seconds for t 0 -> 1 at speed 1

Playback playing(LoopMode mode, double t) {
    Playback p;
    p.set_loop_mode(mode);
    p.set_t(t);
    p.play();
    return p;
}

TEST(Playback, SetTClampsAndIgnoresNaN) {
    Playback p;
    p.set_t(1.5);
    EXPECT_EQ(p.t(), 1);
    p.set_t(-3);
    EXPECT_EQ(p.t(), 0);
    p.set_t(0.25);
    p.set_t(std::nan(""));
    EXPECT_EQ(p.t(), 0.25);
}

TEST(Playback, PausedDoesNotMove) {
    Playback p;
    p.set_t(0.25);
    p.advance(1.0);
    EXPECT_EQ(p.t(), 0.25);
}

TEST(Playback, SpeedScalesTheMotion) {
    Playback p = playing(LoopMode::Loop, 0);
    p.set_speed(2);
    p.advance(0.25 * kPass);
    EXPECT_NEAR(p.t(), 0.5, 1e-15);
}

TEST(Playback, OnceStopsAtOne) {
    Playback p = playing(LoopMode::Once, 0.5);
    p.advance(0.25 * kPass);
    EXPECT_NEAR(p.t(), 0.75, 1e-15);
    p.advance(10 * kPass);
    EXPECT_EQ(p.t(), 1);
    EXPECT_FALSE(p.playing());
    p.play();  // starts over
    EXPECT_EQ(p.t(), 0);
}

TEST(Playback, LoopWraps) {
    Playback p = playing(LoopMode::Loop, 0.75);
    p.advance(0.5 * kPass);
    EXPECT_NEAR(p.t(), 0.25, 1e-15);
    EXPECT_TRUE(p.playing());
}

TEST(Playback, PingPongReversesAtOne) {
    Playback p = playing(LoopMode::PingPong, 0.75);
    p.advance(0.5 * kPass);  // 0.25 up to 1, then 0.25 back
    EXPECT_NEAR(p.t(), 0.75, 1e-15);
    EXPECT_FALSE(p.moving_forward());
    p.advance(0.25 * kPass);
    EXPECT_NEAR(p.t(), 0.5, 1e-15);
}

TEST(Playback, PingPongReversesAtZero) {
    Playback p = playing(LoopMode::PingPong, 0.75);
    p.advance(0.25 * kPass);  // reaches 1
    p.advance(1.25 * kPass);  // 1 down to 0, then 0.25 up
    EXPECT_NEAR(p.t(), 0.25, 1e-12);
    EXPECT_TRUE(p.moving_forward());
}

TEST(Playback, PingPongNeverLeavesTheUnitIntervalForAnyDt) {
    std::mt19937_64 rng(20261213);
    std::uniform_real_distribution<double> exponent(-300, 300);
    Playback p = playing(LoopMode::PingPong, 0.3);
    p.set_speed(Playback::kMaxSpeed);
    for (int i = 0; i < 20000; ++i) {
        const double dt = std::pow(10.0, exponent(rng));
        p.advance(dt);
        ASSERT_GE(p.t(), 0) << dt;
        ASSERT_LE(p.t(), 1) << dt;
    }
    for (double dt : {1e308, 4.0, 8.0, 2.0 * kPass, 1e-320, std::numeric_limits<double>::infinity(),
                      -1.0, std::nan("")}) {
        p.advance(dt);
        ASSERT_GE(p.t(), 0) << dt;
        ASSERT_LE(p.t(), 1) << dt;
    }
}

TEST(Playback, WholeBouncesComeBackToTheStart) {
    Playback p = playing(LoopMode::PingPong, 0.3);
    p.advance(2 * kPass * 1000);  // a thousand round trips
    EXPECT_NEAR(p.t(), 0.3, 1e-9);
    EXPECT_TRUE(p.moving_forward());
}

TEST(Playback, StepFrameMovesOneFrameAndPauses) {
    Playback p = playing(LoopMode::Loop, 0.5);
    p.set_frames_per_second(50);
    EXPECT_NEAR(p.frame_step(), 1.0 / (kPass * 50), 1e-15);
    p.step_frame(+1);
    EXPECT_FALSE(p.playing());
    EXPECT_NEAR(p.t(), 0.5 + p.frame_step(), 1e-15);
    p.step_frame(-1);
    p.step_frame(-1);
    EXPECT_NEAR(p.t(), 0.5 - p.frame_step(), 1e-15);
    p.set_t(1);
    p.step_frame(+1);
    EXPECT_EQ(p.t(), 1);
}

}  // namespace
}  // namespace attitude::viewer
