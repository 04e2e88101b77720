// render_file: pips's renderer as a library. Reads a scene file (an Open Inventor .iv, with its
// .csg beside it when there is one), compiles it, renders it and writes the image, the way
// `pips render FILE -o OUT` does. Usage: render_file SCENE OUT.png|.exr|.ppm [WIDTH HEIGHT]

#include <cstdio>
#include <cstdlib>
#include <exception>

#include <pips/scene.h>

int main(int argc, char** argv) {
    if (argc != 3 && argc != 5) {
        std::fprintf(stderr, "usage: render_file SCENE OUT.png|.exr|.ppm [WIDTH HEIGHT]\n");
        return 2;
    }
    try {
        const pips::scene::Description description = pips::scene::load_scene(argv[1]);
        pips::bvh::BuildReport built;
        const pips::World world = pips::scene::compile_scene(description, {}, &built);

        pips::RenderSettings settings;
        settings.sampling.width = argc == 5 ? std::atoi(argv[3]) : 160;
        settings.sampling.height = argc == 5 ? std::atoi(argv[4]) : 120;
        settings.sampling.spp_max = 16;
        pips::RenderReport report;
        const pips::Image image = pips::render(world, settings, &report);
        pips::write_image(image, argv[2]);
        std::printf("%s: %zu triangles, %zu shapes, BVH %.1f ms; %dx%d, %llu camera rays -> %s\n",
                    argv[1], world.geometry.triangle_count(), world.geometry.shape_count(),
                    built.build_ms, image.width, image.height,
                    static_cast<unsigned long long>(report.camera_rays), argv[2]);
        return 0;
    } catch (const std::exception& e) { // pips::Error: one line naming the file and the fault
        std::fprintf(stderr, "render_file: %s\n", e.what());
        return 1;
    }
}
