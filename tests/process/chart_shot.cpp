#include "chart_shot.h"

#include "synthetic_chart.h"

#include <cmath>

namespace vitrine::test {

ImageData chartShot(const std::array<colour::Vec3, 24>& labD50, int w, int h) {
    SyntheticCamera cam;
    cam.mixing = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    cam.whiteBalanceError = {1.0, 1.0, 1.0};
    cam.p3Boost = false;
    cam.toneExponent = 1.0;
    SyntheticScene scene;
    scene.width = w, scene.height = h;
    scene.background = {0.2, 0.2, 0.2};
    const double pitch = std::sqrt(0.12 * w * h / 26.46); // the chart's frame is 26.5 pitch^2 (synthetic_chart.cpp)
    scene.chartToImage = chartPlacement(0.5 * w, 0.5 * h, pitch, 8, 0.01, -0.01);
    return renderChartPhoto(labD50, cam, scene);
}

} // namespace vitrine::test
