// The generated photo set (photo_set.h): scene, cameras, rendering and the phone-like degradation.
#include "photo_set.h"

#include "vitrine/colour.h"
#include "vitrine/renderer/scene_renderer.h"

#include <OpenImageIO/imageio.h>
#include <opencv2/aruco.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace vitrine::test {
namespace {

constexpr double kPi = std::numbers::pi;

// A texture SIFT can hold on to: a multi-octave value-noise background under thousands of random
// coloured disks of many sizes (blob-like structure at every scale of the DoG pyramid; Lowe 2004 §3).
ImageData richTexture(int w, int h, int disks, float minRadius, float maxRadius, std::mt19937& rng, bool speckle) {
    ImageData img(w, h, 4, PixelType::U8);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> rgb(size_t(w) * h * 3);
    // Value noise: a coarse random grid per octave, bilinearly interpolated (wrapping in x).
    for (int octave = 0; octave < 4; ++octave) {
        const int gx = 8 << octave, gy = std::max(2, (8 << octave) * h / w);
        std::vector<glm::vec3> grid(size_t(gx) * (gy + 1));
        for (auto& g : grid) g = speckle ? glm::vec3(u(rng)) : glm::vec3(u(rng), u(rng), u(rng));
        const float amp = 0.5f / float(1 << octave);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float fx = float(x) * gx / w, fy = float(y) * gy / h;
                const int x0 = int(fx), y0 = std::min(int(fy), gy - 1);
                const float tx = fx - x0, ty = fy - y0;
                auto G = [&](int i, int j) { return grid[size_t(j) * gx + size_t((i % gx + gx) % gx)]; };
                const glm::vec3 v = glm::mix(glm::mix(G(x0, y0), G(x0 + 1, y0), tx), glm::mix(G(x0, y0 + 1), G(x0 + 1, y0 + 1), tx), ty);
                for (int c = 0; c < 3; ++c) rgb[(size_t(y) * w + x) * 3 + c] += amp * v[c];
            }
    }
    for (int k = 0; k < disks; ++k) {
        const float cx = u(rng) * w, cy = u(rng) * h;
        const float r = minRadius * std::pow(maxRadius / minRadius, u(rng)); // log-uniform sizes
        const glm::vec3 col = speckle ? glm::vec3(u(rng) < 0.5f ? 0.05f : 0.95f) : glm::vec3(u(rng), u(rng), u(rng));
        for (int y = std::max(0, int(cy - r)); y <= std::min(h - 1, int(cy + r)); ++y)
            for (int dx = int(-r); dx <= int(r); ++dx) {
                const int x = ((int(cx) + dx) % w + w) % w;
                const float ddx = float(int(cx) + dx) + 0.5f - cx, ddy = float(y) + 0.5f - cy;
                if (ddx * ddx + ddy * ddy > r * r) continue;
                for (int c = 0; c < 3; ++c) rgb[(size_t(y) * w + x) * 3 + c] = col[c];
            }
    }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) img.set(x, y, c, std::clamp(rgb[(size_t(y) * w + x) * 3 + c], 0.02f, 0.98f));
            img.set(x, y, 3, 1.0f);
        }
    return img;
}

// A closed, bumpy sphere: radius r(d) = R (1 + sum_k a_k sin(w_k d . e_k + p_k)) over a UV sphere, with
// equirectangular UVs (a seam of duplicated vertices at u = 0/1).
asset::Primitive bumpyObject(double R, std::mt19937& rng, int rings = 96, int segments = 192) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    struct Lobe {
        glm::dvec3 e;
        double w, a, p;
    };
    std::vector<Lobe> lobes;
    for (int k = 0; k < 6; ++k) {
        const double z = 2 * u(rng) - 1, phi = 2 * kPi * u(rng);
        lobes.push_back({{std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z}, 2 + 3 * u(rng), 0.025 + 0.02 * u(rng), 2 * kPi * u(rng)});
    }
    asset::Primitive p;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const double theta = kPi * i / rings, phi = 2 * kPi * j / segments;
            const glm::dvec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            double r = 1;
            for (const auto& l : lobes) r += l.a * std::sin(l.w * glm::dot(d, l.e) + l.p);
            p.positions.push_back(glm::vec3(R * r * d));
            p.uv0.push_back({float(j) / segments, float(i) / rings});
        }
    auto id = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            if (i > 0) p.indices.insert(p.indices.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
            if (i < rings - 1) p.indices.insert(p.indices.end(), {id(i, j + 1), id(i + 1, j), id(i + 1, j + 1)});
        }
    // Poles: the duplicated pole vertices all sit at the same point; collapse them so the surface is closed.
    for (int j = 0; j <= segments; ++j) {
        p.positions[id(0, j)] = p.positions[id(0, 0)];
        p.positions[id(rings, j)] = p.positions[id(rings, 0)];
    }
    p.normals = asset::computeVertexNormals(p.positions, p.indices);
    return p;
}

// The turntable: a flat disc facing +Y at height y, radius `radius`, as rings of quads (UVs planar).
asset::Primitive disc(double radius, double y, int rings = 24, int segments = 96) {
    asset::Primitive p;
    p.positions.push_back({0.0f, float(y), 0.0f});
    p.uv0.push_back({0.5f, 0.5f});
    for (int i = 1; i <= rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const double r = radius * i / rings, a = 2 * kPi * j / segments;
            p.positions.push_back({float(r * std::cos(a)), float(y), float(r * std::sin(a))});
            p.uv0.push_back({float(0.5 + 0.5 * r / radius * std::cos(a)), float(0.5 + 0.5 * r / radius * std::sin(a))});
        }
    auto id = [&](int i, int j) { return i == 0 ? 0u : std::uint32_t(1 + (i - 1) * segments + (j % segments)); };
    for (int j = 0; j < segments; ++j) p.indices.insert(p.indices.end(), {0u, id(1, j + 1), id(1, j)});
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j < segments; ++j)
            p.indices.insert(p.indices.end(), {id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    p.normals.assign(p.positions.size(), glm::vec3(0, 1, 0));
    return p;
}

// Prints the spec's ArUco markers into the turntable's texture (disc's planar UVs: u = 0.5 + 0.5 x / radius,
// v = 0.5 + 0.5 z / radius, row 0 at v = 0 as in glTF), each texel the mean of 4 x 4 samples so that the
// edges are anti-aliased where they cross texels. Returns the markers' true corners.
std::vector<TrueMarker> printMarkers(ImageData& tex, const PhotoSetSpec& spec, double radius, double y) {
    std::vector<TrueMarker> out;
    auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::PREDEFINED_DICTIONARY_NAME(spec.markerDictionary));
    const int cells = dict->markerSize + 2; // the code's bits and a black border of one cell
    const double s = spec.markerSizeMm, margin = s / cells;
    for (int k = 0; k < spec.markerCount; ++k) {
        cv::Mat bits;
        cv::aruco::drawMarker(dict, k, cells, bits, 1); // one pixel per cell, 0 black, 255 white
        const double a = 2 * kPi * (k + 0.5) / spec.markerCount;
        const glm::dvec3 c(spec.markerRingRadiusMm * std::cos(a), y, spec.markerRingRadiusMm * std::sin(a));
        TrueMarker m;
        m.id = k;
        m.corners = {c + glm::dvec3(-s / 2, 0, -s / 2), c + glm::dvec3(s / 2, 0, -s / 2), c + glm::dvec3(s / 2, 0, s / 2), c + glm::dvec3(-s / 2, 0, s / 2)};
        out.push_back(m);
        auto texel = [&](double x) { return (x / radius * 0.5 + 0.5) * tex.width; };
        const int x0 = std::max(0, int(texel(c.x - s / 2 - margin)) - 1), x1 = std::min(tex.width - 1, int(texel(c.x + s / 2 + margin)) + 1);
        const int z0 = std::max(0, int(texel(c.z - s / 2 - margin)) - 1), z1 = std::min(tex.height - 1, int(texel(c.z + s / 2 + margin)) + 1);
        for (int j = z0; j <= z1; ++j)
            for (int i = x0; i <= x1; ++i) {
                double sum = 0;
                int n = 0, inside = 0;
                for (int sj = 0; sj < 4; ++sj)
                    for (int si = 0; si < 4; ++si) {
                        const double wx = (2 * (i + (si + 0.5) / 4) / tex.width - 1) * radius, wz = (2 * (j + (sj + 0.5) / 4) / tex.height - 1) * radius;
                        const double lx = (wx - c.x) / s + 0.5, lz = (wz - c.z) / s + 0.5; // marker coordinates, [0,1] on the black square
                        const double mm = margin / s;
                        if (lx < -mm || lx >= 1 + mm || lz < -mm || lz >= 1 + mm) continue;
                        ++inside;
                        double v = 0.95; // the white margin
                        if (lx >= 0 && lx < 1 && lz >= 0 && lz < 1) v = bits.at<unsigned char>(int(lz * cells), int(lx * cells)) ? 0.95 : 0.05;
                        sum += v, ++n;
                    }
                if (!inside) continue;
                const double old = tex.get(i, j, 0);
                const float v = float((sum + old * (16 - n)) / 16.0);
                for (int ch = 0; ch < 3; ++ch) tex.set(i, j, ch, v);
            }
    }
    return out;
}

// Prints the spec's ColorChecker into the turntable's texture (the disc's planar UVs, as printMarkers),
// each texel the patch, gap or frame colour at its centre. Returns the patches as printed.
std::vector<TrueChartPatch> printChart(ImageData& tex, const PhotoSetSpec& spec, double radius, double y) {
    std::vector<TrueChartPatch> out;
    const double s = spec.chartPatchMm, gap = 0.2 * s, pitch = s + gap;
    const double halfW = 0.5 * (6 * pitch + gap), halfH = 0.5 * (4 * pitch + gap); // the frame: a gap's border around the patches
    const glm::dvec2 c = spec.chartCentreXZ;
    std::array<std::array<double, 3>, 24> encoded{};
    for (int k = 0; k < 24; ++k) {
        const colour::Vec3 rgb = colour::labD50ToLinearSrgb({spec.chartLabD50[size_t(k)].x, spec.chartLabD50[size_t(k)].y, spec.chartLabD50[size_t(k)].z});
        TrueChartPatch p;
        p.centre = glm::dvec3(c.x - halfW + gap + (k % 6) * pitch + 0.5 * s, y, c.y - halfH + gap + (k / 6) * pitch + 0.5 * s);
        for (int ch = 0; ch < 3; ++ch) {
            const double q = std::round(colour::srgbEncode(std::clamp(rgb[size_t(ch)], 0.0, 1.0)) * 255.0) / 255.0;
            encoded[size_t(k)][size_t(ch)] = q;
            p.albedo[ch] = colour::srgbDecode(q);
        }
        out.push_back(p);
    }
    auto texel = [&](double x) { return (x / radius * 0.5 + 0.5) * tex.width; };
    const int x0 = std::max(0, int(texel(c.x - halfW)) - 1), x1 = std::min(tex.width - 1, int(texel(c.x + halfW)) + 1);
    const int z0 = std::max(0, int(texel(c.y - halfH)) - 1), z1 = std::min(tex.height - 1, int(texel(c.y + halfH)) + 1);
    for (int j = z0; j <= z1; ++j)
        for (int i = x0; i <= x1; ++i) {
            const double wx = (2 * (i + 0.5) / tex.width - 1) * radius - (c.x - halfW), wz = (2 * (j + 0.5) / tex.height - 1) * radius - (c.y - halfH);
            if (wx < 0 || wz < 0 || wx >= 2 * halfW || wz >= 2 * halfH) continue;
            const int col = int((wx - gap) / pitch), row = int((wz - gap) / pitch);
            const bool inPatch = wx >= gap && wz >= gap && col < 6 && row < 4 && wx - gap - col * pitch < s && wz - gap - row * pitch < s;
            for (int ch = 0; ch < 3; ++ch) tex.set(i, j, ch, inPatch ? float(encoded[size_t(row * 6 + col)][size_t(ch)]) : 0.08f);
        }
    return out;
}

void addTextured(asset::Scene& s, asset::Primitive prim, ImageData texture, float roughness, bool unlit, float specular) {
    s.images.push_back(std::move(texture));
    asset::Texture t;
    t.image = int(s.images.size()) - 1;
    s.textures.push_back(t);
    asset::Material m;
    m.baseColorTexture.texture = int(s.textures.size()) - 1;
    m.metallicFactor = 0.0f;
    m.roughnessFactor = roughness;
    m.specularFactor = specular; // 0.3: a matte, mostly Lambertian surface: photogrammetry assumes one
    if (unlit) { // the texture as emission, nothing reflected
        m.emissiveTexture = m.baseColorTexture;
        m.emissiveFactor = glm::vec3(1.0f);
        m.baseColorFactor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
        m.specularFactor = 0.0f;
    }
    s.materials.push_back(m);
    prim.material = int(s.materials.size()) - 1;
    asset::Mesh mesh;
    mesh.primitives.push_back(std::move(prim));
    s.meshes.push_back(std::move(mesh));
    asset::Node n;
    n.mesh = int(s.meshes.size()) - 1;
    s.nodes.push_back(n);
    s.roots.push_back(int(s.nodes.size()) - 1);
}

void append(pipeline::master::TriMesh& m, const asset::Primitive& p) {
    const auto base = std::uint32_t(m.positions.size());
    for (const auto& v : p.positions) m.positions.push_back(glm::dvec3(v));
    for (size_t i = 0; i + 2 < p.indices.size(); i += 3) m.faces.push_back({base + p.indices[i], base + p.indices[i + 1], base + p.indices[i + 2]});
}

// IEC 61966-2-1 sRGB encoding.
float srgbEncode(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

Result<void> writeJpeg(const std::filesystem::path& path, const std::vector<std::uint8_t>& rgb, int w, int h, int quality) {
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) return makeError(path.string() + ": OpenImageIO has no JPEG writer");
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("Compression", "jpeg:" + std::to_string(quality));
    spec.attribute("Make", "Vitrine");
    spec.attribute("Model", "synthetic turntable");
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close())
        return makeError(path.string() + ": cannot write the JPEG: " + out->geterror());
    return {};
}

} // namespace

Result<PhotoSet> makePhotoSet(const std::filesystem::path& dir, const PhotoSetSpec& spec) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return makeError(dir.string() + ": cannot create the folder: " + ec.message());
    std::mt19937 rng(spec.seed);
    PhotoSet set;
    asset::Scene scene;
    scene.sourcePath = "generated photo set";
    const double R = spec.objectRadiusMm;
    asset::Primitive object = bumpyObject(R, rng);
    double bottom = 1e300;
    for (const auto& v : object.positions) bottom = std::min(bottom, double(v.y));
    const double tableRadius = spec.tableRadiusScale * R, tableY = bottom + 0.02 * R;
    asset::Primitive table = disc(tableRadius, tableY); // the object sinks slightly into the disc, as if resting on it
    set.tableHeightMm = tableY;
    append(set.object, object);
    append(set.surface, object);
    append(set.surface, table);
    set.textureStart = {0, std::uint32_t(object.positions.size())};
    set.surfaceUv = object.uv0;
    set.surfaceUv.insert(set.surfaceUv.end(), table.uv0.begin(), table.uv0.end());
    set.objectSizeMm = pipeline::master::bounds(set.object).diagonal();
    set.surfaceTexture.push_back(richTexture(2048, 1024, int(9000 / (spec.textureFeatureScale * spec.textureFeatureScale)), float(1.5 * spec.textureFeatureScale),
                                               float(24.0 * spec.textureFeatureScale), rng, false));
    addTextured(scene, std::move(object), set.surfaceTexture.back(), float(spec.objectRoughness), spec.unlit, float(spec.specular));
    const bool markers = spec.markerSizeMm > 0;
    const int tableSide = markers ? 2048 : 1024;
    const float texelScale = markers ? 2.0f : 1.0f;
    ImageData tableTexture = richTexture(tableSide, tableSide, 6000, 1.0f * texelScale, 7.0f * texelScale, rng, true);
    if (markers) set.markers = printMarkers(tableTexture, spec, tableRadius, tableY);
    if (!spec.chartLabD50.empty() && spec.chartLabD50.size() != 24) return makeError("photo set: a chart has 24 patches, not " + std::to_string(spec.chartLabD50.size()));
    if (spec.chartLabD50.size() == 24) set.chart = printChart(tableTexture, spec, tableRadius, tableY);
    set.surfaceTexture.push_back(tableTexture);
    addTextured(scene, std::move(table), std::move(tableTexture), 0.9f, spec.unlit, float(spec.specular));

    // Cameras on rings around the object, looking at a point a little below its centre.
    const glm::dvec3 target(0.0, -0.15 * R, 0.0);
    const double fy = 0.5 * spec.height / std::tan(0.5 * spec.yfovDeg * kPi / 180.0);
    int index = 0;
    for (size_t ring = 0; ring < spec.ringElevationsDeg.size(); ++ring)
        for (int k = 0; k < spec.photosPerRing; ++k, ++index) {
            const double az = 2 * kPi * (k + 0.5 * double(ring % 2)) / spec.photosPerRing, el = spec.ringElevationsDeg[ring] * kPi / 180.0;
            const glm::dvec3 C = target + spec.distanceMm * glm::dvec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
            const glm::dvec3 f = glm::normalize(target - C), r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0))), d = glm::cross(f, r);
            TruthCamera cam;
            char name[32];
            std::snprintf(name, sizeof name, "photo_%03d.jpg", index);
            cam.name = name;
            cam.R = glm::transpose(glm::dmat3(r, d, f)); // rows: the camera's x (right), y (down), z (forward) in world coordinates
            cam.t = -(cam.R * C);
            cam.fx = cam.fy = fy;
            cam.cx = 0.5 * spec.width, cam.cy = 0.5 * spec.height;
            cam.width = spec.width, cam.height = spec.height;
            set.cameras.push_back(cam);
            // The glTF camera node: looks along its local -Z with +Y up (glTF 2.0 §3.10.1).
            asset::Camera gc;
            gc.yfov = float(spec.yfovDeg * kPi / 180.0);
            gc.znear = 10.0f;
            gc.zfar = 5000.0f;
            scene.cameras.push_back(gc);
            asset::Node n;
            n.camera = int(scene.cameras.size()) - 1;
            n.local = glm::mat4(glm::dmat4(glm::dvec4(r, 0), glm::dvec4(-d, 0), glm::dvec4(-f, 0), glm::dvec4(C, 1)));
            scene.nodes.push_back(n);
            scene.roots.push_back(int(scene.nodes.size()) - 1);
        }

    auto ctx = vk::Context::create();
    if (!ctx) return makeError("photo set: " + ctx.message());
    render::RenderSettings rs;
    rs.width = spec.width, rs.height = spec.height;
    rs.format = render::OutputFormat::Exr; // linear radiance: the degradation below is applied in linear light
    rs.environment.kind = render::EnvironmentSpec::Kind::Uniform;
    rs.environment.radiance = glm::vec3(spec.unlit ? 0.0f : 0.42f);
    if (!spec.unlit) rs.lights.push_back({glm::normalize(glm::vec3(0.3f, -1.0f, -0.4f)), 1.6f, glm::vec3(1.0f)}); // fixed in the world, like a studio lamp
    rs.camera.kind = render::CameraSpec::Kind::Gltf;
    auto renderer = render::SceneRenderer::create(**ctx, scene, rs);
    if (!renderer) return makeError("photo set: " + renderer.message());
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    const double rmax2 = 0.25 * (double(spec.width) * spec.width + double(spec.height) * spec.height);
    for (size_t i = 0; i < set.cameras.size(); ++i) {
        rs.camera.gltfIndex = int(i);
        auto img = (*renderer)->renderToImage(rs);
        if (!img) return makeError("photo set: " + img.message());
        const float gain = spec.gainJitter > 0 ? float(1.0 + spec.gainJitter * (2.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng) - 1.0)) : 1.0f;
        set.gains.push_back(gain);
        std::vector<std::uint8_t> rgb(size_t(spec.width) * spec.height * 3);
        for (int y = 0; y < spec.height; ++y)
            for (int x = 0; x < spec.width; ++x) {
                const double dx = x + 0.5 - 0.5 * spec.width, dy = y + 0.5 - 0.5 * spec.height;
                const float vig = float(1.0 - spec.vignetting * (dx * dx + dy * dy) / rmax2);
                for (int c = 0; c < 3; ++c) {
                    float v = img->get(x, y, c) * vig * gain;
                    v += gauss(rng) * std::sqrt(float(spec.noiseSigma * spec.noiseSigma) + 1e-4f * std::max(v, 0.0f));
                    // A phone-like tone curve (a soft shoulder, 1.6x gain) before the sRGB encoding.
                    v = std::max(v, 0.0f);
                    const float toned = spec.toneCurve ? 1.6f * v / (1.0f + 0.6f * v) : v;
                    rgb[(size_t(y) * spec.width + x) * 3 + size_t(c)] = std::uint8_t(std::lround(255.0f * std::clamp(srgbEncode(std::min(toned, 1.0f)), 0.0f, 1.0f)));
                }
            }
        const auto path = dir / set.cameras[i].name;
        if (auto w = writeJpeg(path, rgb, spec.width, spec.height, spec.jpegQuality); !w) return w.error();
        set.photos.push_back(path);
    }
    if ((*ctx)->validationMessages() != 0)
        return makeError("photo set: the Vulkan validation layer reported " + std::to_string((*ctx)->validationMessages()) + " messages");
    set.rays = makeTruthSurface(set.surface);
    if (!set.rays) return makeError("photo set: Embree could not build the ray-casting scene");
    return set;
}

Result<std::vector<pipeline::texture::PhotoView>> photoViews(const PhotoSet& set, double linearScale) {
    std::vector<pipeline::texture::PhotoView> views;
    for (size_t i = 0; i < set.cameras.size(); ++i) {
        const auto& c = set.cameras[i];
        auto img = readImage(set.photos[i]);
        if (!img) return img.error();
        pipeline::texture::PhotoView v;
        v.name = c.name, v.width = c.width, v.height = c.height, v.fx = c.fx, v.fy = c.fy, v.cx = c.cx, v.cy = c.cy, v.R = c.R, v.t = c.t;
        v.srgb.resize(size_t(c.width) * size_t(c.height) * 3);
        for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x)
                for (int ch = 0; ch < 3; ++ch) {
                    double e = img->get(x, y, ch);
                    if (linearScale != 1.0) e = colour::srgbEncode(std::min(1.0, colour::srgbDecode(e) * linearScale));
                    v.srgb[(size_t(y) * size_t(c.width) + size_t(x)) * 3 + size_t(ch)] = std::uint8_t(std::lround(255.0 * e));
                }
        views.push_back(std::move(v));
    }
    return views;
}

glm::vec3 trueAlbedo(const PhotoSet& set, std::uint32_t face, float u, float v) {
    const auto& F = set.surface.faces[face];
    const size_t t = F[0] >= set.textureStart.back() ? set.textureStart.size() - 1 : 0;
    const glm::vec2 uv = (1.0f - u - v) * set.surfaceUv[F[0]] + u * set.surfaceUv[F[1]] + v * set.surfaceUv[F[2]];
    const ImageData& img = set.surfaceTexture[t];
    const float x = uv.x * float(img.width) - 0.5f, y = std::clamp(uv.y * float(img.height) - 0.5f, 0.0f, float(img.height - 1));
    const int x0 = int(std::floor(x)), y0 = std::min(int(y), img.height - 1), y1 = std::min(y0 + 1, img.height - 1);
    const float fx = x - float(x0), fy = y - float(y0);
    auto at = [&](int xx, int yy) {
        xx = ((xx % img.width) + img.width) % img.width;
        glm::vec3 c;
        for (int ch = 0; ch < 3; ++ch) c[ch] = float(colour::srgbDecode(img.get(xx, yy, ch)));
        return c;
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y1), at(x0 + 1, y1), fx), fy);
}

} // namespace vitrine::test
