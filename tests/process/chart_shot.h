#pragma once
// The ColorChecker shot that goes with a rendered photo set (tests/reconstruct/photo_set.h): the photos test
// puts it among the views, and the bundled sample's generator (make_sample_photos.cpp) writes it into
// assets/turntable/. One definition, so that the sample is the kind of set the test proves works.
#include "vitrine/colour.h"
#include "vitrine/image.h"

#include <array>

namespace vitrine::test {

// A w x h shot (RGB U8, sRGB-encoded) by a camera close to the photo set's (no channel mixing, no cast, no
// boost, the plain sRGB curve), the chart at about a tenth of the frame, slightly turned and tilted.
// labD50: the 24 reference patches (X-Rite order, pipeline/colour/reference.h).
ImageData chartShot(const std::array<colour::Vec3, 24>& labD50, int w, int h);

} // namespace vitrine::test
