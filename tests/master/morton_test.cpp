// master::mortonOrder (morton.h): a permutation that keeps consecutive points close.
#include "vitrine/pipeline/master/morton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>

using vitrine::pipeline::master::mortonOrder;

namespace {

// Mean distance between points consecutive in `order`, in grid steps.
double meanStep(const std::vector<glm::dvec3>& p, const std::vector<std::uint32_t>& order) {
    double sum = 0;
    for (size_t k = 1; k < order.size(); ++k) sum += glm::length(p[order[k]] - p[order[k - 1]]);
    return sum / double(order.size() - 1);
}

} // namespace

TEST(MortonOrder, isAPermutationThatKeepsNeighboursTogether) {
    // A 32^3 grid of 2 mm steps, numbered at random.
    std::vector<glm::dvec3> p;
    for (int z = 0; z < 32; ++z)
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) p.push_back(glm::dvec3(x, y, z) * 2.0);
    std::mt19937 rng(7);
    std::shuffle(p.begin(), p.end(), rng);
    const auto order = mortonOrder(p);
    ASSERT_EQ(order.size(), p.size());
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::uint32_t> identity(p.size());
    std::iota(identity.begin(), identity.end(), 0u);
    EXPECT_EQ(sorted, identity);
    // Along a Z-curve most steps are one grid step and the mean stays below 2 steps (measured 2.93 mm,
    // 1.46 steps); the random numbering's mean step is measured 42.2 mm (21 steps).
    std::vector<std::uint32_t> shuffled = identity;
    const double before = meanStep(p, shuffled), after = meanStep(p, order);
    std::printf("mean step between consecutive points: %.2f mm at random, %.2f mm along the curve\n", before, after);
    EXPECT_GT(before, 30.0);
    EXPECT_LT(after, 2 * 2.0);
}

TEST(MortonOrder, handlesEmptyAndCoincidentPoints) {
    EXPECT_TRUE(mortonOrder({}).empty());
    const auto order = mortonOrder(std::vector<glm::dvec3>(5, glm::dvec3(1, 2, 3)));
    EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 1, 2, 3, 4})); // ties by index
}
