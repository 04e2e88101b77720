#pragma once
// The random scenes and rays the traversal tests run over: a soup of every primitive kind in
// [-1, 1]^3, and rays through it from outside and inside, some axis-parallel, some bounded.

#include <random>
#include <vector>

#include "core/geometry/geometry.h"

namespace pips::test {

/// A soup of every kind: small triangles, and spheres, cylinders and boxes under random rotations
/// and non-uniform scales, inside [-1, 1]^3.
inline GeometryInput random_scene(std::uint32_t seed, int triangles, int shapes_per_kind) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_real_distribution<float> size(0.05f, 0.25f);
    GeometryInput in;
    for (int i = 0; i < triangles; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const float s = size(rng);
        in.triangles.push_back({c + Vec3{u(rng), u(rng), u(rng)} * s,
                                c + Vec3{u(rng), u(rng), u(rng)} * s,
                                c + Vec3{u(rng), u(rng), u(rng)} * s});
    }
    auto placement = [&] {
        return Affine::translate({u(rng), u(rng), u(rng)}) *
               Affine::rotate({u(rng), u(rng), u(rng) + 1.5f}, u(rng) * 3.0f) *
               Affine::scale({size(rng) * 4, size(rng) * 4, size(rng) * 4});
    };
    for (int i = 0; i < shapes_per_kind; ++i) {
        in.spheres.push_back({placement(), 0.2f + size(rng)});
        in.cylinders.push_back({placement(), 0.1f + size(rng), 0.2f + size(rng)});
        in.boxes.push_back({placement(), {0.2f + size(rng), 0.2f + size(rng), 0.2f + size(rng)}});
    }
    return in;
}

/// Rays from outside the unit cube through it, and from inside, in every direction.
inline std::vector<Ray> random_rays(std::uint32_t seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::normal_distribution<float> g;
    std::vector<Ray> rays;
    for (int i = 0; i < n; ++i) {
        const Vec3 o = i % 2 ? Vec3{u(rng), u(rng), u(rng)} * 3.0f : Vec3{u(rng), u(rng), u(rng)};
        const Vec3 target{u(rng), u(rng), u(rng)};
        Vec3 d = i % 2 ? target - o : Vec3{g(rng), g(rng), g(rng)};
        if (i % 7 == 0) d[i % 3] = 0.0f; // axis-parallel components
        if (length_squared(d) == 0.0f) d = {0, 0, 1};
        rays.push_back({o, d, 0.0f, i % 5 == 0 ? 2.0f : kInf});
    }
    return rays;
}

} // namespace pips::test
