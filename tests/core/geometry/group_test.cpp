// Packets traced together (Geometry::intersect_group and occluded_group,
// core/bvh/traverse_group.h): every lane's closest hit and occlusion must be the single-ray
// kernel's, bit for bit, whether its packet went with the group, on its own (another octant than
// the group's) or ray by ray (a packet that mixes octants), and whatever the other packets of the
// group hit or miss.

#include <cmath>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/ray_stream.h"
#include "tests/support/random_geometry.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// A bent sheet of 2 x 48 x 48 small triangles over [-2, 2]^2 (camera packets part ways at its
/// leaves), the random soup of every shape kind above it, and a CSG card corner (a quad cut by
/// a sphere) lying on the sheet.
GeometryInput sheet_scene() {
    GeometryInput in = test::random_scene(17, 60, 4);
    const int n = 48;
    auto at = [&](int i, int j) {
        const float x = -2.0f + 4.0f * float(i) / float(n), y = -2.0f + 4.0f * float(j) / float(n);
        return Vec3{x, y, -1.5f + 0.2f * std::sin(2.0f * x) * std::cos(1.5f * y)};
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            in.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            in.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    csg::Tree card;
    const std::int32_t quad =
        card.surface({{{-1.8f, -1.8f, -1.2f}, {-0.8f, -1.8f, -1.2f}, {-0.8f, -0.8f, -1.2f}},
                      {{-1.8f, -1.8f, -1.2f}, {-0.8f, -0.8f, -1.2f}, {-1.8f, -0.8f, -1.2f}}});
    const std::int32_t round = card.sphere({Affine::translate({-1.3f, -1.3f, -1.2f}), 0.6f});
    card.intersect(quad, round);
    in.csg.push_back(card);
    return in;
}

/// Camera rays from a pinhole above the scene through a w x h image, in 4x4 pixel blocks (so
/// every W rays are one packet), as the renderer orders them. The view is centred, so packets on
/// the image's centre lines mix octants and the two halves of the image differ in octant. Every
/// 7th ray is bounded short of the sheet, every 11th starts past the soup.
RayStream camera_stream(int w, int h) {
    RayStream s;
    const Vec3 eye{0.05f, -0.03f, 4.0f};
    for (int by = 0; by < h; by += 4)
        for (int bx = 0; bx < w; bx += 4)
            for (int y = by; y < by + 4; ++y)
                for (int x = bx; x < bx + 4; ++x) {
                    const float u = (float(x) + 0.5f) / float(w) - 0.5f;
                    const float v = (float(y) + 0.5f) / float(h) - 0.5f;
                    Ray r{eye, Vec3{0.7f * u, 0.5f * v, -1.0f}, 0.0f, kInf};
                    const std::size_t i = s.size();
                    if (i % 7 == 3) r.tmax = 4.5f;
                    if (i % 11 == 5) r.tmin = 4.6f;
                    s.push(r);
                }
    return s;
}

void check_lane(const Geometry& g, const Ray& ray, const HitK<W>& h, const vbool<W>& occ, int l,
                int& hits) {
    const Hit one = g.intersect1(ray);
    CHECK(lane(h.prim, l) == one.prim);
    CHECK(lane(h.kind, l) == one.kind);
    CHECK(lane(h.t, l) == one.t);
    if (one.prim >= 0) {
        ++hits;
        CHECK(lane(h.ng.x, l) == Approx(one.ng.x).margin(1e-6));
        CHECK(lane(h.ng.y, l) == Approx(one.ng.y).margin(1e-6));
        CHECK(lane(h.ng.z, l) == Approx(one.ng.z).margin(1e-6));
        CHECK(lane(h.u, l) == Approx(one.u).margin(1e-6));
    }
    CHECK(lane(occ, l) == g.occluded1(ray));
}

} // namespace

TEST_CASE("packets traced as a group hit what single rays hit", "[geometry][traversal]") {
    const Geometry g = Geometry::build(sheet_scene());
    const RayStream s = camera_stream(96, 64);
    REQUIRE(s.size() % W == 0);
    const std::size_t packets = s.size() / W;
    int hits = 0, lanes = 0;
    // Groups of every size up to kGroup, starting anywhere (so they mix the image's halves), with
    // one packet in three partly inactive and one in five not active at all.
    for (std::size_t first = 0, n = 1; first < packets; first += n, n = n % kGroup + 1) {
        const int m = int(std::min(n, packets - first));
        RayK<W> rays[kGroup];
        vbool<W> active[kGroup];
        for (int p = 0; p < m; ++p) {
            const std::size_t i = (first + std::size_t(p)) * W;
            rays[p] = s.packet<W>(i);
            const std::size_t k = first + std::size_t(p);
            active[p] = s.active<W>(i);
            if (k % 3 == 1) active[p] = active[p] & first_lanes<W>(W / 2 + 1);
            if (k % 5 == 2) active[p] = active[p] & !active[p];
        }
        HitK<W> h[kGroup];
        vbool<W> occ[kGroup];
        g.intersect_group(rays, active, m, h);
        g.occluded_group(rays, active, m, occ);
        for (int p = 0; p < m; ++p)
            for (int l = 0; l < W; ++l) {
                if (!lane(active[p], l)) {
                    CHECK_FALSE(lane(occ[p], l));
                    continue;
                }
                INFO("packet " << first + std::size_t(p) << " lane " << l);
                check_lane(g, s.ray((first + std::size_t(p)) * W + std::size_t(l)), h[p], occ[p], l,
                           hits);
                ++lanes;
            }
    }
    CHECK(lanes > 4000);
    CHECK(hits > lanes / 2); // most rays meet the sheet, the soup or the card
}

TEST_CASE("camera streams traced in groups equal single rays", "[geometry][traversal]") {
    const Geometry g = Geometry::build(sheet_scene());
    // 84 x 60: a stream that is no whole number of groups; and one shorter than a packet.
    for (const auto& [w, h] : {std::pair{84, 60}, std::pair{4, 4}}) {
        INFO(w << " x " << h);
        RayStream s = camera_stream(w, h);
        if (w == 4) {
            RayStream five;
            for (std::size_t i = 0; i < 5; ++i) five.push(s.ray(i));
            s = five;
        }
        HitStream hits;
        std::vector<std::uint8_t> occ;
        g.intersect(s, hits);
        g.occluded(s, occ);
        HitStream parts;
        parts.resize(s.padded_size());
        std::vector<std::uint8_t> occ_parts(s.padded_size(), 0);
        const std::size_t half = s.size() / 2 / 16 * 16;
        g.intersect(s, 0, half, parts), g.intersect(s, half, s.size(), parts);
        g.occluded(s, 0, half, occ_parts), g.occluded(s, half, s.size(), occ_parts);
        for (std::size_t i = 0; i < s.size(); ++i) {
            INFO("ray " << i);
            const Hit one = g.intersect1(s.ray(i));
            CHECK(hits.prim[i] == one.prim);
            CHECK(hits.t[i] == one.t);
            CHECK(parts.prim[i] == one.prim);
            CHECK(parts.t[i] == one.t);
            CHECK(bool(occ[i]) == g.occluded1(s.ray(i)));
            CHECK(occ_parts[i] == occ[i]);
        }
    }
}
