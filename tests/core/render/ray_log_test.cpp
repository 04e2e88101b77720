// core/render/ray_log.h: a render's log holds every ray it traced, by kind, and does not change
// the image.

#include <cstring>

#include <tbb/global_control.h>

#include "core/render/ray_log.h"
#include "core/render/render.h"
#include "scene/builtin.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

std::size_t logged(const RayLog& log, RayLog::Kind kind) {
    std::size_t n = 0;
    for (const RayStream& s : log.streams(kind)) n += s.size();
    return n;
}

} // namespace

TEST_CASE("a ray log holds every ray the render traced, by kind", "[render][ray_log]") {
    const World world = scene::builtin_scene("test");
    RenderSettings settings;
    settings.sampling.width = 64;
    settings.sampling.height = 48;
    settings.sampling.spp_max = 4;
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    RenderReport plain_report, logged_report;
    const Image plain = render(world, settings, &plain_report);
    RayLog log;
    settings.ray_log = &log;
    const Image image = render(world, settings, &logged_report);
    test::require_finite(plain);
    test::require_finite(image);
    // Recording changes nothing.
    REQUIRE(image.rgb.size() == plain.rgb.size());
    CHECK(std::memcmp(image.rgb.data(), plain.rgb.data(), image.rgb.size() * sizeof(float)) == 0);
    CHECK(logged_report.shadow_rays == plain_report.shadow_rays);
    // Every ray of each kind, and the counts agree with the report (the test scene has mirrors
    // and no transparent material, so each shadow ray is traced once).
    CHECK(log.rays(RayLog::Kind::camera) == logged_report.camera_rays);
    CHECK(logged(log, RayLog::Kind::camera) == logged_report.camera_rays);
    CHECK(log.rays(RayLog::Kind::shadow) == logged_report.shadow_rays);
    CHECK(log.rays(RayLog::Kind::secondary) ==
          logged_report.reflection_rays + logged_report.refraction_rays);
    CHECK(logged_report.reflection_rays > 0);
    // Camera rays start at the camera.
    const RayStream& first = log.streams(RayLog::Kind::camera).front();
    const Ray r = first.ray(0);
    CHECK(r.org.x == world.camera.position.x);
    CHECK(r.org.y == world.camera.position.y);
    CHECK(r.org.z == world.camera.position.z);
}

TEST_CASE("a ray log keeps whole streams up to its limit", "[render][ray_log]") {
    RayLog log(20);
    RayStream s;
    for (int i = 0; i < 12; ++i) s.push(Ray{{float(i), 0, 0}, {0, 0, 1}, 0, 1});
    log.record(RayLog::Kind::shadow, s);
    log.record(RayLog::Kind::shadow, s);           // takes the count past 20: kept
    log.record(RayLog::Kind::shadow, s);           // beyond: dropped
    log.record(RayLog::Kind::camera, RayStream{}); // empty streams are not kept
    CHECK(log.streams(RayLog::Kind::shadow).size() == 2);
    CHECK(log.rays(RayLog::Kind::shadow) == 24);
    CHECK(log.streams(RayLog::Kind::camera).empty());
    CHECK(log.streams(RayLog::Kind::shadow)[1].ray(11).org.x == 11.0f);
}
