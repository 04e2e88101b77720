// trace_mesh: pips as a BVH library on a mesh of the caller's own. Builds a BVH over an indexed
// grid of triangles and a sphere, then traces one ray, a packet of W rays with an active mask,
// and a stream, for closest hit and any hit, checking each answer it prints. Exits 1 when an
// answer is wrong. docs/api.md walks through it.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <pips/pips.h>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "trace_mesh: wrong: %s\n", what);
        ++failures;
    }
}

/// An n x n grid of squares over [-1, 1]^2 in the plane z = 0, two triangles a square, as
/// vertex and index buffers. Square (i, j) holds triangles 2 (j n + i) and 2 (j n + i) + 1.
void grid(int n, std::vector<float>& xyz, std::vector<std::uint32_t>& indices) {
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            xyz.insert(xyz.end(), {-1.0f + 2.0f * float(i) / float(n),
                                   -1.0f + 2.0f * float(j) / float(n), 0.0f});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto v = std::uint32_t(j * (n + 1) + i), up = v + std::uint32_t(n + 1);
            indices.insert(indices.end(), {v, v + 1, up + 1, v, up + 1, up});
        }
}

} // namespace

int main() {
    constexpr int n = 64;
    std::vector<float> xyz;
    std::vector<std::uint32_t> indices;
    grid(n, xyz, indices);

    // The primitives, by kind; a hit reports its kind and its index in that kind's list.
    pips::GeometryInput input;
    const std::size_t first = pips::append_triangle_mesh(
        input.triangles, xyz.data(), xyz.size() / 3, indices.data(), indices.size() / 3);
    pips::SphereInput ball;
    ball.object_to_world = pips::Affine::translate({0.0f, 0.0f, 2.0f});
    ball.radius = 0.5f;
    input.spheres.push_back(ball);

    pips::bvh::Config config; // binned SAH; the defaults are the renderer's
    pips::bvh::BuildReport report;
    const pips::Geometry scene = pips::Geometry::build(input, config, &report);
    std::printf("built %zu triangles, %zu shapes: %zu nodes, depth %d, SAH cost %.2f, %.2f ms\n",
                scene.triangle_count(), scene.shape_count(), report.nodes, report.depth,
                report.sah_cost, report.build_ms);
    check(scene.triangle_count() == 2 * n * n && scene.shape_count() == 1, "primitive counts");

    // One ray, closest hit: straight down onto square (10, 20) of the grid, beside the sphere.
    const float x = -1.0f + (10.5f / n) * 2.0f, y = -1.0f + (20.25f / n) * 2.0f;
    const pips::Ray down{{x, y, 5.0f}, {0.0f, 0.0f, -1.0f}, 0.0f, pips::kInf};
    const pips::Hit hit = scene.intersect1(down);
    std::printf("one ray: kind %d, triangle %d, t %.4f, barycentrics (%.4f, %.4f)\n", hit.kind,
                hit.prim, hit.t, hit.u, hit.v);
    check(hit.kind == int(pips::PrimKind::triangle), "one ray: kind");
    // Local (0.5, 0.25) lies below the square's diagonal: its first triangle.
    check(hit.prim == int(first) + 2 * (20 * n + 10), "one ray: triangle");
    check(std::fabs(hit.t - 5.0f) < 1e-5f, "one ray: distance");
    // The barycentrics weigh the triangle's corners v1 and v2 into the hit point.
    const std::uint32_t* corners = &indices[3 * std::size_t(hit.prim)];
    const auto corner = [&](int c, int axis) { return xyz[3 * corners[c] + std::size_t(axis)]; };
    const float w0 = 1.0f - hit.u - hit.v;
    check(std::fabs(w0 * corner(0, 0) + hit.u * corner(1, 0) + hit.v * corner(2, 0) - x) < 1e-5f &&
              std::fabs(w0 * corner(0, 1) + hit.u * corner(1, 1) + hit.v * corner(2, 1) - y) <
                  1e-5f,
          "one ray: barycentrics");

    // The same ray from above the sphere hits the sphere first; any hit says only "blocked".
    const pips::Ray through_ball{{0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, -1.0f}, 0.0f, pips::kInf};
    const pips::Hit ball_hit = scene.intersect1(through_ball);
    check(ball_hit.kind == int(pips::PrimKind::sphere) && ball_hit.prim == 0 &&
              std::fabs(ball_hit.t - 2.5f) < 1e-5f,
          "one ray: the sphere in front");
    check(scene.occluded1(down), "any hit: the grid blocks");
    const pips::Ray up{{x, y, 0.5f}, {0.0f, 0.0f, 1.0f}, 0.0f, pips::kInf};
    check(!scene.occluded1(up), "any hit: nothing above the grid");

    // A stream of rays, one per cell of a 128 x 128 raster over the grid, traced packet by
    // packet (W at a time); every answer must be the single-ray kernel's, bit for bit. The
    // raster is offset so that no ray meets an edge shared by two triangles, where either
    // triangle is a right answer.
    pips::RayStream rays;
    constexpr int side = 128;
    rays.reserve(side * side);
    for (int j = 0; j < side; ++j)
        for (int i = 0; i < side; ++i)
            rays.push({{-1.0f + (float(i) + 0.3f) * 2.0f / side,
                        -1.0f + (float(j) + 0.6f) * 2.0f / side, 5.0f},
                       {0.0f, 0.0f, -1.0f},
                       0.0f,
                       pips::kInf});
    pips::HitStream hits;
    scene.intersect(rays, hits);
    std::vector<std::uint8_t> blocked;
    scene.occluded(rays, blocked);
    int stream_hits = 0, agree = 0;
    for (std::size_t r = 0; r < rays.size(); ++r) {
        const pips::Hit one = scene.intersect1(rays.ray(r));
        stream_hits += hits.prim[r] >= 0;
        agree += hits.prim[r] == one.prim && hits.kind[r] == one.kind && hits.t[r] == one.t &&
                 bool(blocked[r]) == (one.prim >= 0);
    }
    std::printf("stream: %zu rays, %d hits, %d as the single-ray kernel\n", rays.size(),
                stream_hits, agree);
    check(stream_hits == side * side, "stream: every ray hits");
    check(agree == side * side, "stream: the single-ray kernel's answers");

    // One packet of W rays (the first W of the stream) with its last lane switched off: the
    // inactive lane is neither traced nor written, so only the others are read.
    constexpr int K = pips::W;
    const pips::RayK<K> packet = rays.packet<K>(0);
    const pips::vbool<K> active = pips::first_lanes<K>(K - 1);
    const pips::HitK<K> packet_hits = scene.intersect(packet, active);
    const pips::vbool<K> packet_blocked = scene.occluded(packet, active);
    pips::HitStream lanes;
    lanes.resize(K);
    lanes.store(0, packet_hits);
    int lanes_right = 0;
    for (int l = 0; l < K - 1; ++l)
        lanes_right += lanes.prim[std::size_t(l)] == hits.prim[std::size_t(l)] &&
                       lanes.t[std::size_t(l)] == hits.t[std::size_t(l)];
    std::printf("packet: %d lanes, %d active, %d as the stream\n", K, K - 1, lanes_right);
    check(lanes_right == K - 1, "packet: the active lanes' hits");
    check(pips::all(packet_blocked | !active), "packet: every active lane blocked");

    if (failures) return 1;
    std::printf("trace_mesh: all answers right\n");
    return 0;
}
