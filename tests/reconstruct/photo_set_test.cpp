// The photo-set generator agrees with its own truth: the rendered photos (Vitrine's renderer) and the
// ray-cast depth (Embree, COLMAP's camera conventions) see the same silhouette, so a flipped axis, a wrong
// field of view or a misplaced principal point in either fails here before any reconstruction test.
#include "photo_set.h"
#include "testsupport.h"

#include "vitrine/image.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vitrine::test {
namespace {

TEST(PhotoSet, RenderedSilhouetteMatchesTheRayCastDepth) {
    PhotoSetSpec spec;
    spec.width = 320, spec.height = 240;
    spec.photosPerRing = 3;
    const auto dir = scratchDir("photo_set_silhouette");
    auto set = makePhotoSet(dir, spec);
    ASSERT_TRUE(set.ok()) << set.message();
    ASSERT_EQ(set->photos.size(), 6u);
    EXPECT_NEAR(set->objectSizeMm, 2 * std::sqrt(3.0) * spec.objectRadiusMm, 0.25 * 2 * std::sqrt(3.0) * spec.objectRadiusMm);
    for (size_t i = 0; i < set->photos.size(); ++i) {
        auto photo = readImage(set->photos[i]);
        ASSERT_TRUE(photo.ok()) << photo.message();
        ASSERT_EQ(photo->width, spec.width);
        ASSERT_EQ(photo->height, spec.height);
        const TrueMaps maps = trueMaps(*set, set->cameras[i]);
        EXPECT_GT(maps.coverage, 0.3) << set->photos[i];
        // Background (no surface along the ray): the uniform environment, a flat grey. Surface: textured.
        // A pixel is "flat" when its 3x3 neighbourhood varies by less than 12/255 (noise and JPEG stay under).
        size_t agree = 0, total = 0;
        for (int y = 1; y + 1 < spec.height; ++y)
            for (int x = 1; x + 1 < spec.width; ++x) {
                bool all = true, none = true;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) (maps.depth.at(x + dx, y + dy) > 0 ? none : all) = false;
                if (!all && !none) continue; // silhouette edge: antialiased
                float lo = 1, hi = 0;
                for (int dy = -2; dy <= 2; ++dy)
                    for (int dx = -2; dx <= 2; ++dx) {
                        const int xx = std::clamp(x + dx, 0, spec.width - 1), yy = std::clamp(y + dy, 0, spec.height - 1);
                        const float g = photo->get(xx, yy, 1);
                        lo = std::min(lo, g), hi = std::max(hi, g);
                    }
                const bool flat = hi - lo < 12.0f / 255.0f;
                ++total;
                if (flat == none) ++agree;
            }
        // Textured surface has some flat 5x5 spots (inside a large disk); the background has none with texture.
        EXPECT_GT(double(agree) / double(total), 0.9) << set->photos[i] << ": rendered and ray-cast silhouettes disagree";
        // The depth of the image centre is about the camera's distance to the look-at point less the radius.
        const float dc = maps.depth.at(spec.width / 2, spec.height / 2);
        EXPECT_GT(dc, spec.distanceMm - 1.3 * spec.objectRadiusMm) << set->photos[i];
        EXPECT_LT(dc, spec.distanceMm - 0.7 * spec.objectRadiusMm) << set->photos[i];
    }
}

} // namespace
} // namespace vitrine::test
