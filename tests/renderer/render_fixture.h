#pragma once
// A gtest fixture holding one Vulkan context (validation on, tests/support/test_main.cpp) for a test
// suite; every test fails if the validation layer reported anything while it ran.
#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <memory>

namespace vitrine::test {

class RenderFixture : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto c = vk::Context::create();
        ASSERT_TRUE(c.ok()) << c.message();
        context() = std::move(*c);
    }
    static void TearDownTestSuite() { context().reset(); }
    void SetUp() override {
        ASSERT_TRUE(context());
        m_before = context()->validationMessages();
    }
    void TearDown() override {
        if (!context()) return;
        EXPECT_EQ(context()->validationMessages(), m_before) << "the Vulkan validation layer reported messages (see stderr)";
    }
    // Uploads and renders; an empty image (and a failed expectation) on error.
    static ImageData render(const asset::Scene& scene, const render::RenderSettings& s) {
        auto r = render::SceneRenderer::create(*context(), scene, s);
        EXPECT_TRUE(r.ok()) << r.message();
        if (!r) return {};
        auto img = (*r)->renderToImage(s);
        EXPECT_TRUE(img.ok()) << img.message();
        return img ? std::move(*img) : ImageData{};
    }
    static std::unique_ptr<vk::Context>& context() {
        static std::unique_ptr<vk::Context> ctx;
        return ctx;
    }

private:
    int m_before = 0;
};

} // namespace vitrine::test
