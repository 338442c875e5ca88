// CPU reference: the shader's outgoing radiance under a uniform environment equals a Monte-Carlo
// integral of the same BSDF (GGX, height-correlated Smith, Schlick Fresnel), plus the same
// multiple-scattering lobe, over a grid of roughness, F0 and view angle, within 1 % (measured: 0.5 %).
// The Monte-Carlo estimator uses stratified cosine-weighted sampling, which shares nothing with the
// GGX importance sampling (Hammersley) that builds the shader's DFG table.
#include "testsupport.h"

#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

using namespace vitrine;

namespace {

constexpr double kPi = std::numbers::pi;

// Directional albedo of the single-scattering specular lobe: integral of F D V 4 NoL NoV / (4 NoL NoV)
// ... written as  E = integral f(l) cos(l) dl  with f = F D Vis.  `fresnel = false` gives E with F = 1.
double specularAlbedo(double f0, double roughness, double NoV, bool fresnel) {
    const double alpha = roughness * roughness, a2 = alpha * alpha;
    const double sv = std::sqrt(1.0 - NoV * NoV);
    const int strata = 700; // 700 x 700 stratified samples
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double sum = 0;
    for (int i = 0; i < strata; ++i)
        for (int j = 0; j < strata; ++j) {
            const double u1 = (i + u(rng)) / strata, u2 = (j + u(rng)) / strata;
            const double r = std::sqrt(u1), phi = 2 * kPi * u2;
            const double lx = r * std::cos(phi), ly = r * std::sin(phi), lz = std::sqrt(std::max(0.0, 1 - u1));
            // V = (sv, 0, NoV); H = normalize(V + L)
            double hx = sv + lx, hy = ly, hz = NoV + lz;
            const double hl = std::sqrt(hx * hx + hy * hy + hz * hz);
            hx /= hl, hy /= hl, hz /= hl;
            const double NoL = lz, NoH = hz, VoH = sv * hx + NoV * hz;
            if (NoL <= 0) continue;
            const double d = NoH * NoH * (a2 - 1) + 1;
            const double D = a2 / (kPi * d * d);
            const double gv = NoL * std::sqrt(NoV * NoV * (1 - a2) + a2), gl = NoV * std::sqrt(NoL * NoL * (1 - a2) + a2);
            const double vis = 0.5 / (gv + gl);
            const double F = fresnel ? f0 + (1 - f0) * std::pow(1 - VoH, 5) : 1.0;
            sum += kPi * F * D * vis; // f cos / pdf with pdf = cos / pi
        }
    return sum / (double(strata) * strata);
}

// The multiple-scattering completion of Fdez-Agüera 2019 (Eqs. 8-13), for a metal (F90 = 1).
double withMultipleScattering(double f0, double fssEss, double ess) {
    const double ems = 1 - ess, favg = f0 + (1 - f0) / 21.0;
    const double fms = fssEss * favg / (1 - ems * favg);
    return fssEss + fms * ems;
}

} // namespace

TEST(BsdfReference, shaderMatchesMonteCarloUnderUniformEnvironment) {
    const double roughnesses[] = {0.3, 0.5, 0.75, 1.0};
    const double f0s[] = {0.3, 0.8};
    const double angles[] = {0.0, 45.0, 70.0};
    struct Cell {
        double r, f0, theta, expected;
    };
    std::vector<Cell> cells;
    asset::Scene scene;
    // One small tilted quad per cell (a metal of base colour F0, so no diffuse lobe), laid out on a grid
    // and seen by an orthographic camera looking down -Z: V = +Z for every pixel.
    for (double r : roughnesses)
        for (double f0 : f0s)
            for (double theta : angles) {
                const double NoV = std::cos(theta * kPi / 180.0);
                const double fssEss = specularAlbedo(f0, r, NoV, true), ess = specularAlbedo(f0, r, NoV, false);
                cells.push_back({r, f0, theta, withMultipleScattering(f0, fssEss, ess)});
                const int k = int(cells.size()) - 1;
                const glm::vec3 centre(-270.0f + 60.0f * float(k % 10), 60.0f - 60.0f * float(k / 10), 0.0f);
                const float t = float(theta * kPi / 180.0);
                const glm::vec3 n(0.0f, std::sin(t), std::cos(t)); // tilted about X towards +Y
                const glm::vec3 ex(1, 0, 0), ey = glm::cross(n, ex);
                asset::Primitive p;
                const float h = 20.0f;
                p.positions = {centre - h * ex - h * ey, centre + h * ex - h * ey, centre + h * ex + h * ey, centre - h * ex + h * ey};
                p.normals.assign(4, n);
                p.indices = {0, 1, 2, 0, 2, 3};
                asset::Material m;
                m.baseColorFactor = glm::vec4(float(f0), float(f0), float(f0), 1.0f);
                m.metallicFactor = 1.0f;
                m.roughnessFactor = float(r);
                scene.materials.push_back(m);
                p.material = int(scene.materials.size()) - 1;
                scene.meshes.push_back({"", {p}});
                asset::Node node;
                node.mesh = int(scene.meshes.size()) - 1;
                scene.nodes.push_back(node);
                scene.roots.push_back(int(scene.nodes.size()) - 1);
            }
    asset::Camera cam;
    cam.type = asset::Camera::Type::Orthographic;
    cam.ymag = 90.0f;
    cam.znear = 1.0f;
    cam.zfar = 5000.0f;
    scene.cameras.push_back(cam);
    asset::Node camNode;
    camNode.camera = 0;
    camNode.local[3] = glm::vec4(0, 0, 1000.0f, 1.0f);
    scene.nodes.push_back(camNode);
    scene.roots.push_back(int(scene.nodes.size()) - 1);

    render::RenderSettings s;
    s.width = 600;
    s.height = 180; // 1 px per mm: x in [-300, 300], y in [-90, 90]
    s.camera.kind = render::CameraSpec::Kind::Gltf;
    s.environment.kind = render::EnvironmentSpec::Kind::Uniform;
    s.environment.radiance = glm::vec3(1.0f);
    s.format = render::OutputFormat::Exr;
    int validation = -1;
    auto img = render::renderOffscreen(scene, s, &validation);
    ASSERT_TRUE(img.ok()) << img.message();
    EXPECT_EQ(validation, 0);

    double worst = 0;
    for (size_t k = 0; k < cells.size(); ++k) {
        const int px = 300 + (-270 + 60 * int(k % 10)), py = 90 - (60 - 60 * int(k / 10));
        const double shader = img->get(px, py, 1);
        const double rel = std::abs(shader - cells[k].expected) / cells[k].expected;
        worst = std::max(worst, rel);
        std::printf("r %.2f F0 %.1f view %4.0f deg: shader %.4f  Monte Carlo %.4f  (%.2f %%)\n", cells[k].r, cells[k].f0,
                    cells[k].theta, shader, cells[k].expected, rel * 100);
        EXPECT_LT(rel, 0.01) << "r " << cells[k].r << " F0 " << cells[k].f0 << " view " << cells[k].theta;
    }
    std::printf("largest relative difference: %.2f %%\n", worst * 100);
}
