// The packed ORM map (orm.h).
#include "vitrine/pipeline/bake/orm.h"

#include "vitrine/material_math.h"

#include <algorithm>

namespace vitrine::pipeline::bake {

ImageData ormLevel(const ImageData& gloss, const ImageData& occlusion) {
    ImageData orm(gloss.width, gloss.height, 4, PixelType::U8);
    for (int y = 0; y < gloss.height; ++y)
        for (int x = 0; x < gloss.width; ++x) {
            orm.set(x, y, 0, occlusion.get(x, y, 0));
            orm.set(x, y, 1, material::roughnessFromGloss(gloss.get(x, y, 0)));
            orm.set(x, y, 2, 0.0f);
            orm.set(x, y, 3, 1.0f);
        }
    return orm;
}

std::vector<ImageData> ormChain(const std::vector<ImageData>& gloss, const std::vector<ImageData>& occlusion) {
    std::vector<ImageData> orm;
    for (size_t i = 0; i < std::min(gloss.size(), occlusion.size()); ++i) orm.push_back(ormLevel(gloss[i], occlusion[i]));
    return orm;
}

} // namespace vitrine::pipeline::bake
