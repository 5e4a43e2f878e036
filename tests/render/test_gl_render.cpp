// Headless OpenGL on Mesa (llvmpipe), what only OpenGL has: the context is
// OpenGL 4.5 core. ctest label "gl". The checks both backends share (the GPU
// runs the library's pipeline, the keys where they belong, winding, depth,
// MSAA, transparency, determinism) are test_render.cpp's, run on OpenGL as
// Backends/Render.<check>/gl.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <string>

#include "backends.hpp"

namespace attitude::render {
namespace {

class Gl : public ::testing::Test {
  protected:
    static void TearDownTestSuite() { headless_.reset(); }
    void SetUp() override {
        if (!headless_) headless_ = Headless::open(Backend::Gl);
        ASSERT_NE(headless_, nullptr) << "no OpenGL device";
    }
    static Device& device() { return *headless_->device; }
    static inline std::unique_ptr<Headless> headless_;
};

TEST_F(Gl, ContextIsOpenGL45OnMesa) {
    const DeviceInfo& i = device().info();
    EXPECT_EQ(i.api, "OpenGL");
    EXPECT_NE(i.version.find("4.5"), std::string::npos) << i.version;
    std::cout << "renderer: " << i.renderer << " | " << i.version << " | " << i.context << "\n";
}

}  // namespace
}  // namespace attitude::render
