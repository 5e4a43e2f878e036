// Shards (golden/shards.cpp) on synthetic cases, no GPU: --shard parsing,
// a partition that puts every case in exactly one shard, the same on every
// call, balanced by cost; joining reports of several workers or shards.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "golden/shards.hpp"

namespace attitude::golden {
namespace {

Case make_case(const std::string& name, int width, int height, std::size_t frames) {
    Case c;
    c.name = name;
    c.scenario.image.width = width;
    c.scenario.image.height = height;
    c.frames = frames;
    return c;
}

std::vector<Case> varied_cases(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<Case> cases;
    for (std::size_t i = 0; i < n; ++i) {
        const int w = 160 + static_cast<int>(rng() % 1600), h = 120 + static_cast<int>(rng() % 900);
        cases.push_back(make_case("case-" + std::to_string(1000 + i), w, h,
                                  rng() % 5 == 0 ? 1 + rng() % 12 : 1));
    }
    return cases;
}

TEST(Shards, ParseRefusesWhatIsNotKOfN) {
    auto ok = parse_shard("3/4");
    ASSERT_TRUE(ok.ok());
    EXPECT_EQ(*ok, (ShardSpec{3, 4}));
    for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
             {"", "--shard : expected K/N, shard K of N (for example 2/4)"},
             {"4", "--shard 4: expected K/N, shard K of N (for example 2/4)"},
             {"a/4",
              "--shard a/4: expected K/N with whole numbers, shard K of N (for example 2/4)"},
             {"1/4 ",
              "--shard 1/4 : expected K/N with whole numbers, shard K of N (for example 2/4)"},
             {"0/4", "--shard 0/4: K must be in 1..4"},
             {"5/4", "--shard 5/4: K must be in 1..4"},
             {"-1/4", "--shard -1/4: K must be in 1..4"},
             {"1/0", "--shard 1/0: N must be in 1..10000"},
             {"1/99999999999",
              "--shard 1/99999999999: expected K/N with whole numbers, shard K of N (for example "
              "2/4)"},
         }) {
        auto r = parse_shard(text);
        ASSERT_FALSE(r.ok()) << text;
        EXPECT_EQ(r.error().message, message);
    }
}

TEST(Shards, EveryCaseIsInExactlyOneShardAndTheSplitIsTheSameEachTime) {
    const auto cases = varied_cases(137, 7);
    for (int n : {1, 2, 3, 4, 7, 200}) {
        std::vector<int> owner(cases.size(), 0);
        for (int k = 1; k <= n; ++k) {
            const auto mine = shard_of(cases, {k, n});
            EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
            EXPECT_EQ(mine, shard_of(cases, {k, n})) << "shard " << k << "/" << n;
            for (std::size_t i : mine)
                ++owner[i];
        }
        EXPECT_TRUE(std::all_of(owner.begin(), owner.end(), [](int o) { return o == 1; }))
            << n << " shards";
    }
}

TEST(Shards, TheSplitDoesNotDependOnTheOrderTheCasesCameIn) {
    auto cases = varied_cases(60, 3);
    std::vector<std::string> first;
    for (std::size_t i : shard_of(cases, {2, 4}))
        first.push_back(cases[i].name);
    std::reverse(cases.begin(), cases.end());
    std::vector<std::string> second;
    for (std::size_t i : shard_of(cases, {2, 4}))
        second.push_back(cases[i].name);
    std::sort(first.begin(), first.end());
    std::sort(second.begin(), second.end());
    EXPECT_EQ(first, second);
}

TEST(Shards, ShardsAreBalancedByCost) {
    const auto cases = varied_cases(500, 11);
    double total = 0;
    for (const auto& c : cases)
        total += case_cost(c);
    for (int n : {2, 4, 8}) {
        double largest = 0;
        for (int k = 1; k <= n; ++k) {
            double cost = 0;
            for (std::size_t i : shard_of(cases, {k, n}))
                cost += case_cost(cases[i]);
            largest = std::max(largest, cost);
        }
        EXPECT_LT(largest, 1.02 * total / n) << n << " shards";
    }
}

TEST(Shards, CostGrowsWithPixelsFramesAndSamples) {
    const Case small = make_case("a", 320, 240, 1), large = make_case("b", 1920, 1080, 1),
               many = make_case("c", 320, 240, 9);
    EXPECT_GT(case_cost(large), 5 * case_cost(small));
    EXPECT_DOUBLE_EQ(case_cost(many), 9 * case_cost(small));
    Case one_sample = small;
    one_sample.scenario.image.samples = 1;
    EXPECT_LT(case_cost(one_sample), case_cost(small));
    Case broken = large;
    broken.error = "broken.json: $.keys: required";
    EXPECT_LT(case_cost(broken), case_cost(small));
}

ImageResult image(const std::string& name, Backend b, std::size_t frame, Status status) {
    ImageResult r;
    r.name = name;
    r.backend = b;
    r.frame = frame;
    r.status = status;
    return r;
}

TEST(Shards, JoinedReportsHaveOnePerBackendWithTheImagesInOrder) {
    DriverRecord lavapipe{"Vulkan", "llvmpipe (LLVM 15.0.6, 256 bits)", "1.3", "headless",
                          "22.3.6"};
    DriverRecord llvmpipe{"OpenGL", "llvmpipe (LLVM 15.0.6, 256 bits)", "4.5", "OSMesa", "22.3.6"};
    BackendReport vk1{
        Backend::Vulkan, true, "", lavapipe, {image("b", Backend::Vulkan, 0, Status::Passed)}, 2.0};
    BackendReport gl1{Backend::Gl, true, "", llvmpipe, {image("c", Backend::Gl, 0, Status::Failed)},
                      1.0};
    BackendReport vk2{Backend::Vulkan,
                      true,
                      "",
                      lavapipe,
                      {image("a", Backend::Vulkan, 1, Status::Passed),
                       image("a", Backend::Vulkan, 0, Status::Passed)},
                      3.0};
    BackendReport empty{Backend::Gl, true, "", {}, {}, 0.0};  // a worker that drew nothing
    const auto joined = join_reports({empty, vk1, gl1, vk2});
    ASSERT_EQ(joined.size(), 2u);
    EXPECT_EQ(joined[0].backend, Backend::Gl);
    EXPECT_EQ(joined[0].device, llvmpipe);
    EXPECT_TRUE(joined[0].device_ok);
    EXPECT_EQ(joined[0].device_error, "");
    ASSERT_EQ(joined[1].images.size(), 3u);
    EXPECT_EQ(joined[1].images[0].name + std::to_string(joined[1].images[0].frame), "a0");
    EXPECT_EQ(joined[1].images[1].name + std::to_string(joined[1].images[1].frame), "a1");
    EXPECT_EQ(joined[1].images[2].name, "b");
    EXPECT_DOUBLE_EQ(joined[1].seconds, 3.0);  // the parts ran at once

    // A part with another device, or none, is said.
    DriverRecord other = lavapipe;
    other.mesa = "23.1.0";
    BackendReport vk3{
        Backend::Vulkan, true, "", other, {image("d", Backend::Vulkan, 0, Status::Passed)}, 1.0};
    BackendReport vk4{Backend::Vulkan, false, "no Vulkan device", {}, {}, 0.0};
    const auto mixed = join_reports({vk1, vk3, vk4});
    ASSERT_EQ(mixed.size(), 1u);
    EXPECT_FALSE(mixed[0].device_ok);
    EXPECT_NE(mixed[0].device_error.find("another device"), std::string::npos)
        << mixed[0].device_error;
    EXPECT_NE(mixed[0].device_error.find("no Vulkan device"), std::string::npos)
        << mixed[0].device_error;
}

}  // namespace
}  // namespace attitude::golden
