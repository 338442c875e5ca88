// Mip chains (pipeline/include/vitrine/pipeline/bake/mips.h) on small synthetic images.
#include "vitrine/pipeline/bake/mips.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace vitrine;
using namespace vitrine::pipeline::bake;

TEST(BakeMips, blackWhiteCheckerAveragesInLinearLightTo188) {
    ImageData img(8, 8, 4, PixelType::U8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            for (int c = 0; c < 4; ++c)
                img.set(x, y, c, c == 3 ? 1.0f : float((x + y) % 2));
    const auto chain = diffuseMipChain(img);
    ASSERT_EQ(chain.size(), 4u);
    for (size_t l = 1; l < chain.size(); ++l)
        for (size_t i = 0; i < chain[l].bytes.size(); ++i)
            EXPECT_EQ(int(chain[l].bytes[i]), i % 4 == 3 ? 255 : 188) << "level " << l;
}

TEST(BakeMips, everyLevelHasItsSizeDownToOneByOne) {
    const ImageData h(256, 64, 1, PixelType::U16);
    const auto chain = linearMipChain(h);
    ASSERT_EQ(chain.size(), 9u);
    for (size_t l = 0; l < chain.size(); ++l) {
        EXPECT_EQ(chain[l].width, std::max(1, 256 >> int(l)));
        EXPECT_EQ(chain[l].height, std::max(1, 64 >> int(l)));
        EXPECT_EQ(chain[l].type, PixelType::U16);
    }
    EXPECT_TRUE(linearMipChain(ImageData()).empty());
}

TEST(BakeMips, heightAndOcclusionAreAveraged) {
    ImageData h(2, 2, 1, PixelType::U16);
    h.set(0, 0, 0, 0.0f), h.set(1, 0, 0, 0.25f), h.set(0, 1, 0, 0.5f), h.set(1, 1, 0, 1.0f);
    const auto chain = linearMipChain(h);
    ASSERT_EQ(chain.size(), 2u);
    EXPECT_NEAR(chain[1].get(0, 0, 0), 0.4375f, 1.0f / 65535);
}

TEST(BakeMips, normalsStayUnitAndTheirSpreadLowersGloss) {
    std::mt19937 rng(7);
    std::normal_distribution<float> tilt(0.0f, 0.3f);
    const int n = 64;
    ImageData nm(n, n, 4, PixelType::U8), g(n, n, 1, PixelType::U8);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            // Left half: bumpy normals; right half: all +Z.
            const glm::vec3 v =
                x < n / 2 ? glm::normalize(glm::vec3(tilt(rng), tilt(rng), 1.0f)) : glm::vec3(0, 0, 1);
            for (int c = 0; c < 3; ++c)
                nm.set(x, y, c, v[c] * 0.5f + 0.5f);
            nm.set(x, y, 3, 1.0f);
            g.set(x, y, 0, 0.8f);
        }
    std::vector<ImageData> normals, gloss;
    normalGlossMipChains(nm, g, normals, gloss);
    ASSERT_EQ(normals.size(), 7u);
    ASSERT_EQ(gloss.size(), 7u);
    for (size_t l = 1; l < normals.size(); ++l) {
        const ImageData& L = normals[l];
        for (int y = 0; y < L.height; ++y)
            for (int x = 0; x < L.width; ++x) {
                const glm::vec3 v(L.get(x, y, 0) * 2 - 1, L.get(x, y, 1) * 2 - 1, L.get(x, y, 2) * 2 - 1);
                ASSERT_NEAR(glm::length(v), 1.0f, 0.01f) << "level " << l;
            }
    }
    // Flat half keeps g0 at every level; the bumpy half loses gloss, more at each level.
    const ImageData& g1 = gloss[1];
    EXPECT_NEAR(g1.get(g1.width - 1, 0, 0), 0.8f, 1.0f / 255);
    double prev = 0.8;
    for (size_t l = 1; l + 1 < gloss.size(); ++l) {
        double mean = 0;
        for (int y = 0; y < gloss[l].height; ++y)
            for (int x = 0; x < gloss[l].width / 2; ++x)
                mean += gloss[l].get(x, y, 0);
        mean /= gloss[l].height * (gloss[l].width / 2);
        EXPECT_LT(mean, prev) << "level " << l;
        prev = mean;
    }
    // Toksvig: for one level's texel, sigma^2 = (1 - L) / L widens alpha^2.
    EXPECT_FLOAT_EQ(toksvigGloss(0.8f, 1.0f), 0.8f);
    EXPECT_NEAR(toksvigAlphaSq(alphaSqFromGloss(0.8f), 0.9f), std::pow(0.2f, 4.0f) + 0.1f / 0.9f, 1e-6);
    EXPECT_LT(toksvigGloss(0.8f, 0.9f), 0.8f);
}
