#include "scene/pov_write.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "core/io/atomic_file.h"

namespace pips::scene {

namespace {

/// Nine significant digits: every float reads back as itself.
std::string num(float v) {
    if (!std::isfinite(v)) v = v > 0 ? 1e30f : v < 0 ? -1e30f : 0.0f;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    return buf;
}

std::string vec(const Vec3& v) {
    std::string s = "<";
    s.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z)).append(">");
    return s;
}

/// POV-Ray's matrix keyword for x' = L x + p: rows are the images of the axes, then p.
std::string matrix(const Affine& a) {
    return "matrix <" + num(a.cx.x) + ", " + num(a.cx.y) + ", " + num(a.cx.z) + ", " + num(a.cy.x) +
           ", " + num(a.cy.y) + ", " + num(a.cy.z) + ", " + num(a.cz.x) + ", " + num(a.cz.y) +
           ", " + num(a.cz.z) + ", " + num(a.p.x) + ", " + num(a.p.y) + ", " + num(a.p.z) + ">";
}

Vec3 cdiv(const Vec3& a, const Vec3& b) {
    const auto d = [](float x, float y) { return y > 0.0f ? x / y : 0.0f; };
    return {d(a.x, b.x), d(a.y, b.y), d(a.z, b.z)};
}

float median(std::vector<float> v) {
    if (v.empty()) return 0.0f;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
}

/// The mean colour of a texture's level 0 (a scalar map reads as grey).
Vec3 texture_mean(const Texture& t) {
    double sum[3] = {0, 0, 0};
    const std::size_t n = std::size_t(t.width()) * std::size_t(t.height());
    for (int c = 0; c < 3; ++c) {
        const float* p = t.plane(c);
        for (std::size_t i = 0; i < n; ++i) sum[c] += p[i];
    }
    return {float(sum[0] / double(n)), float(sum[1] / double(n)), float(sum[2] / double(n))};
}

/// The texture's pixels as an Image (top row first), each channel times `tint`.
Image texture_image(const Texture& t, const Vec3& tint) {
    Image img(t.width(), t.height());
    const float k[3] = {tint.x, tint.y, tint.z};
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x) {
            float* px = img.pixel(x, y);
            for (int c = 0; c < 3; ++c) px[c] = t.texel(c, x, t.height() - 1 - y) * k[c];
        }
    return img;
}

class Writer {
public:
    Writer(const WorldInput& w, const PovOptions& o) : w_(w), o_(o) {}

    PovScene run() {
        const Camera& c = w_.camera;
        if (!(length(c.forward) > 0.0f) || !(length(c.up) > 0.0f))
            throw Error("POV-Ray export: the camera has no view frame");
        out_ << "// " << (w_.name.empty() ? std::string("scene") : w_.name)
             << ", written by pips export --pov for POV-Ray 3.7 (docs/pov-ray.md)\n"
             << "#version 3.7;\n\n";
        globals();
        camera();
        lights();
        surface_scales();
        for (std::size_t m = 0; m < w_.materials.size(); ++m) material(m);
        out_ << "\n";
        triangles();
        shapes();
        for (const csg::Tree& t : w_.geometry.csg) csg_tree(t);
        PovScene s;
        s.text = out_.str();
        s.textures = std::move(textures_);
        return s;
    }

private:
    void globals() {
        out_ << "global_settings {\n  assumed_gamma 1.0\n  max_trace_level "
             << std::max(1, o_.max_trace_level) << "\n  adc_bailout " << num(o_.adc_bailout)
             << "\n  ambient_light rgb " << vec(w_.ambient_light) << "\n}\n"
             << "background { color rgb " << vec(w_.background) << " }\n\n";
    }

    void camera() {
        const Camera& c = w_.camera;
        // The image spans up (length 1) at distance 0.5 / tan(height_angle / 2), so the vertical
        // field of view is pips' whatever the image's shape; right follows the image's aspect.
        const float distance = 0.5f / std::tan(0.5f * c.height_angle);
        out_ << "// vertical field of view " << num(c.height_angle * 57.2957795f)
             << " degrees\ncamera {\n  perspective\n  location " << vec(c.position)
             << "\n  direction " << vec(normalize(c.forward) * distance) << "\n  up "
             << vec(normalize(c.up)) << "\n  right " << vec(normalize(c.right))
             << " * image_width / image_height\n}\n\n";
    }

    void lights() {
        for (const Light& l : w_.lights) {
            out_ << "light_source {\n";
            switch (l.kind) {
            case Light::Kind::point:
                out_ << "  " << vec(l.position) << "\n  color rgb " << vec(l.intensity) << "\n";
                break;
            case Light::Kind::directional:
                out_ << "  " << vec(l.direction * -1e6f) << "\n  color rgb " << vec(l.intensity)
                     << "\n  parallel\n  point_at <0, 0, 0>\n";
                break;
            case Light::Kind::spot: {
                const float degrees = l.cut_off_angle * 57.2957795f;
                out_ << "  " << vec(l.position) << "\n  color rgb " << vec(l.intensity)
                     << "\n  spotlight\n  point_at " << vec(l.position + l.direction)
                     << "\n  radius " << num(degrees) << "\n  falloff " << num(degrees)
                     << "\n  tightness " << num(128.0f * l.drop_off_rate) << "\n";
                break;
            }
            case Light::Kind::area: {
                const Vec3 centre = l.position + (l.edge_u + l.edge_v) * 0.5f;
                const int n = std::max(2, o_.area_light_size);
                out_ << "  " << vec(centre) << "\n  color rgb " << vec(l.intensity)
                     << "\n  area_light " << vec(l.edge_u) << ", " << vec(l.edge_v) << ", " << n
                     << ", " << n << "\n";
                if (o_.area_light_adaptive >= 0)
                    out_ << "  adaptive " << o_.area_light_adaptive << "\n";
                if (o_.area_light_jitter) out_ << "  jitter\n";
                if (o_.area_illumination) out_ << "  area_illumination on\n";
                break;
            }
            }
            out_ << "}\n";
        }
        out_ << "\n";
    }

    /// Per material, the typical length of dP/ds and dP/dt on its triangles (for the strength of
    /// its bump map, which POV-Ray measures per texel).
    void surface_scales() {
        std::vector<std::vector<float>> s(w_.materials.size()), t(w_.materials.size());
        const auto add = [&](int m, const TriangleShading& sh) {
            if (m < 0 || std::size_t(m) >= s.size()) return;
            const float ls = length(sh.dpds), lt = length(sh.dpdt);
            if (ls > 0.0f && std::isfinite(ls)) s[std::size_t(m)].push_back(ls);
            if (lt > 0.0f && std::isfinite(lt)) t[std::size_t(m)].push_back(lt);
        };
        for (std::size_t i = 0; i < w_.surfaces.triangles.size(); ++i)
            if (i < w_.triangle_material.size())
                add(w_.triangle_material[i], w_.surfaces.triangles[i]);
        for (std::size_t i = 0; i < w_.surfaces.csg.size() && i < w_.csg_material.size(); ++i)
            if (w_.surfaces.csg[i].triangle &&
                w_.surfaces.csg[i].index < w_.surfaces.csg_triangles.size())
                add(w_.csg_material[i],
                    w_.surfaces.csg_triangles[w_.surfaces.csg[i].index].shading);
        for (std::size_t m = 0; m < s.size(); ++m) scale_.push_back({median(s[m]), median(t[m])});
    }

    /// A PNG for the texture times tint (sRGB-encoded colour, or linear data), shared by every
    /// material that asks for the same one; returns its path relative to the .pov file.
    std::string texture_file(const Texture& t, const Vec3& tint, Encoding e) {
        const auto key = std::make_tuple(&t, tint.x, tint.y, tint.z, int(e));
        const auto found = files_.find(key);
        if (found != files_.end()) return found->second;
        const std::string file =
            o_.texture_folder + "/t" + std::to_string(textures_.size()) + ".png";
        textures_.push_back({file, texture_image(t, tint), e});
        files_.emplace(key, file);
        return file;
    }

    void material(std::size_t index) {
        const Material& m = w_.materials[index];
        const MaterialMaps* maps =
            index < w_.material_maps.size() ? &w_.material_maps[index] : nullptr;
        const auto slot = [&](TextureSlot s) -> const MaterialMap* {
            if (!maps || !(*maps)[s].texture) return nullptr;
            return &(*maps)[s];
        };
        const float tau = std::clamp(m.transparency, 0.0f, 1.0f);
        const float opaque = 1.0f - tau;
        const float top = max_component(m.diffuse);
        // pips filters refracted light by the diffuse colour scaled to a largest channel of 1
        // and weights the local terms by 1 - transparency; POV-Ray weights them by 1 - filter
        // and filters by filter times the pigment. So a transparent pigment is that filter
        // colour, and the diffuse factor brings back the diffuse colour's brightness.
        const bool clear = tau > 0.0f;
        const Vec3 filter_colour = top > 0.0f ? m.diffuse * (1.0f / top) : Vec3{1, 1, 1};
        float diffuse = 1.0f;
        Vec3 pigment = m.diffuse; // the pigment's mean colour (for the ambient ratio)
        const MaterialMap* dmap = slot(TextureSlot::diffuse);
        out_ << "#declare M" << index << " = texture {\n  pigment { ";
        if (dmap) {
            const Vec3 tint = dmap->modulate ? m.diffuse : Vec3{1, 1, 1};
            const std::string file = texture_file(*dmap->texture, tint, Encoding::srgb);
            pigment = texture_mean(*dmap->texture) * tint;
            out_ << "uv_mapping image_map { png \"" << file << "\" gamma srgb interpolate 2";
            if (clear) out_ << " filter all " << num(tau);
            out_ << " } }\n";
        } else if (clear) {
            pigment = filter_colour;
            diffuse = top;
            out_ << "rgbf <" << num(pigment.x) << ", " << num(pigment.y) << ", " << num(pigment.z)
                 << ", " << num(tau) << "> }\n";
        } else if (max_component(m.diffuse) <= 0.0f && max_component(m.emissive) > 0.0f) {
            // Black, glowing (an area light's own face): the glow as the pigment, lit by nothing.
            pigment = m.emissive;
            diffuse = 0.0f;
            out_ << "rgb " << vec(pigment) << " }\n";
        } else {
            out_ << "rgb " << vec(pigment) << " }\n";
        }
        // Ambient: POV-Ray's multiplies the pigment. Exact where the ambient map is the diffuse
        // map's texture (or neither is mapped), else the ratio of the means.
        const MaterialMap* amap = slot(TextureSlot::ambient);
        Vec3 ambient;
        if (amap && dmap && amap->texture == dmap->texture) {
            const Vec3 a = amap->modulate ? m.ambient : Vec3{1, 1, 1};
            const Vec3 d = dmap->modulate ? m.diffuse : Vec3{1, 1, 1};
            ambient = cdiv(a, d);
        } else {
            Vec3 mean = m.ambient;
            if (amap)
                mean = texture_mean(*amap->texture) * (amap->modulate ? m.ambient : Vec3{1, 1, 1});
            ambient = cdiv(mean, pigment);
        }
        if (dmap && clear) diffuse = 1.0f;
        // Emission: pips adds it whatever the transparency; POV-Ray multiplies the pigment and
        // 1 - filter. A black pigment (a light's own face) glows in the emissive colour.
        Vec3 emission{0, 0, 0};
        if (max_component(m.emissive) > 0.0f && max_component(pigment) > 0.0f)
            emission = cdiv(m.emissive, pigment) * (opaque > 0.0f ? 1.0f / opaque : 0.0f);
        // Blinn: POV-Ray's specular is not weighted by 1 - filter, pips' is.
        const float specular = (m.specular.x + m.specular.y + m.specular.z) / 3.0f * opaque;
        const float exponent = std::max(1.0f, 128.0f * m.shininess);
        const MaterialMap* bmap = slot(TextureSlot::bump);
        if (bmap) {
            // A tilt of bump_scale * dh/ds / |dP/ds| in pips; POV-Ray's image bump map tilts by
            // bump_size per unit of height change from one texel to the next.
            const auto [ls, lt] = scale_[index];
            const float ps = ls > 0.0f ? float(bmap->texture->width()) / ls : 0.0f;
            const float pt = lt > 0.0f ? float(bmap->texture->height()) / lt : 0.0f;
            const float per_texel = ps > 0.0f && pt > 0.0f ? std::sqrt(ps * pt) : std::max(ps, pt);
            const float size = maps->bump_scale * per_texel;
            const std::string file = texture_file(*bmap->texture, {1, 1, 1}, Encoding::linear);
            out_ << "  normal { uv_mapping bump_map { png \"" << file
                 << "\" gamma 1.0 interpolate 2 bump_size " << num(size) << " } }\n";
        }
        out_ << "  finish {\n    ambient rgb " << vec(ambient) << "\n    diffuse " << num(diffuse)
             << "\n";
        if (max_component(emission) > 0.0f) out_ << "    emission rgb " << vec(emission) << "\n";
        if (specular > 0.0f)
            out_ << "    specular " << num(specular) << "\n    roughness " << num(1.0f / exponent)
                 << "\n";
        const Vec3 mirror = m.mirror_weight();
        if (max_component(mirror) > 0.0f) out_ << "    reflection { rgb " << vec(mirror) << " }\n";
        out_ << "  }\n}\n";
        if (clear) out_ << "#declare I" << index << " = interior { ior " << num(m.ior) << " }\n";
    }

    bool transparent(int m) const {
        return m >= 0 && std::size_t(m) < w_.materials.size() &&
               w_.materials[std::size_t(m)].transparency > 0.0f;
    }
    bool emissive(int m) const {
        return m >= 0 && std::size_t(m) < w_.materials.size() &&
               max_component(w_.materials[std::size_t(m)].emissive) > 0.0f;
    }

    /// One mesh2 of triangles (corners and their shading, flat where none), vertices, normals
    /// and texture coordinates shared where equal; `extra` goes before the closing brace.
    void mesh2(const std::vector<TriangleInput>& tris,
               const std::vector<const TriangleShading*>& shading, const std::string& indent,
               const std::string& extra) {
        const auto index = [](std::map<std::tuple<float, float, float>, int>& m,
                              std::vector<Vec3>& list, const Vec3& v) {
            const auto [it, added] = m.emplace(std::make_tuple(v.x, v.y, v.z), int(list.size()));
            if (added) list.push_back(v);
            return it->second;
        };
        std::map<std::tuple<float, float, float>, int> pm, nm, um;
        std::vector<Vec3> ps, ns, us;
        std::vector<std::array<int, 3>> pi, ni, ui;
        bool smooth = false, mapped = false;
        for (const TriangleShading* s : shading) {
            if (!s) continue;
            if (length(s->n0) > 0.0f || length(s->n1) > 0.0f || length(s->n2) > 0.0f) smooth = true;
            if (s->s0 != 0 || s->t0 != 0 || s->s1 != 0 || s->t1 != 0 || s->s2 != 0 || s->t2 != 0)
                mapped = true;
        }
        for (std::size_t k = 0; k < tris.size(); ++k) {
            const TriangleInput& t = tris[k];
            pi.push_back({index(pm, ps, t.v0), index(pm, ps, t.v1), index(pm, ps, t.v2)});
            const TriangleShading* s = shading[k];
            if (smooth) {
                const Vec3 flat = normalize(triangle_normal(t));
                const auto pick = [&](const Vec3& n) { return length(n) > 0.0f ? n : flat; };
                const Vec3 n0 = s ? pick(s->n0) : flat, n1 = s ? pick(s->n1) : flat,
                           n2 = s ? pick(s->n2) : flat;
                ni.push_back({index(nm, ns, n0), index(nm, ns, n1), index(nm, ns, n2)});
            }
            if (mapped) {
                const Vec3 a = s ? Vec3{s->s0, s->t0, 0} : Vec3{0, 0, 0};
                const Vec3 b = s ? Vec3{s->s1, s->t1, 0} : Vec3{0, 0, 0};
                const Vec3 c = s ? Vec3{s->s2, s->t2, 0} : Vec3{0, 0, 0};
                ui.push_back({index(um, us, a), index(um, us, b), index(um, us, c)});
            }
        }
        const auto list = [&](const char* name, const std::vector<Vec3>& v, bool two) {
            out_ << indent << "  " << name << " { " << v.size();
            for (const Vec3& e : v)
                out_ << ",\n"
                     << indent << "    "
                     << (two ? std::string("<")
                                   .append(num(e.x))
                                   .append(", ")
                                   .append(num(e.y))
                                   .append(">")
                             : vec(e));
            out_ << " }\n";
        };
        const auto faces = [&](const char* name, const std::vector<std::array<int, 3>>& f) {
            out_ << indent << "  " << name << " { " << f.size();
            for (const auto& e : f)
                out_ << ",\n" << indent << "    <" << e[0] << ", " << e[1] << ", " << e[2] << ">";
            out_ << " }\n";
        };
        out_ << indent << "mesh2 {\n";
        list("vertex_vectors", ps, false);
        if (smooth) list("normal_vectors", ns, false);
        if (mapped) list("uv_vectors", us, true);
        faces("face_indices", pi);
        if (smooth) faces("normal_indices", ni);
        if (mapped) faces("uv_indices", ui);
        out_ << extra << indent << "}\n";
    }

    std::string dressing(int m, const std::string& indent, bool interior = true) const {
        std::string s = indent + "  texture { M" + std::to_string(std::max(0, m)) + " }\n";
        if (interior && transparent(m)) s += indent + "  interior { I" + std::to_string(m) + " }\n";
        if (emissive(m)) s += indent + "  no_shadow\n";
        return s;
    }

    /// The free triangles, one mesh2 per material.
    void triangles() {
        std::map<int, std::vector<std::size_t>> by_material;
        for (std::size_t i = 0; i < w_.geometry.triangles.size(); ++i)
            by_material[i < w_.triangle_material.size() ? w_.triangle_material[i] : 0].push_back(i);
        for (const auto& [m, list] : by_material) {
            std::vector<TriangleInput> tris;
            std::vector<const TriangleShading*> shading;
            for (std::size_t i : list) {
                tris.push_back(w_.geometry.triangles[i]);
                shading.push_back(i < w_.surfaces.triangles.size() ? &w_.surfaces.triangles[i]
                                                                   : nullptr);
            }
            out_ << "// material " << m << ": " << tris.size() << " triangles\n";
            mesh2(tris, shading, "", dressing(m, ""));
        }
    }

    void shape(const char* what, const std::string& indent, const std::string& body,
               const Affine& to_world, const std::string& extra) {
        out_ << indent << what << " {\n"
             << indent << "  " << body << "\n"
             << indent << "  " << matrix(to_world) << "\n"
             << extra << indent << "}\n";
    }

    void shapes() {
        const auto mat = [](const std::vector<int>& v, std::size_t i) {
            return i < v.size() ? v[i] : 0;
        };
        for (std::size_t i = 0; i < w_.geometry.spheres.size(); ++i) {
            const SphereInput& s = w_.geometry.spheres[i];
            shape("sphere", "", "<0, 0, 0>, " + num(s.radius), s.object_to_world,
                  dressing(mat(w_.sphere_material, i), ""));
        }
        for (std::size_t i = 0; i < w_.geometry.cylinders.size(); ++i) {
            const CylinderInput& c = w_.geometry.cylinders[i];
            shape("cylinder", "",
                  vec({0, -0.5f * c.height, 0}) + ", " + vec({0, 0.5f * c.height, 0}) + ", " +
                      num(c.radius),
                  c.object_to_world, dressing(mat(w_.cylinder_material, i), ""));
        }
        for (std::size_t i = 0; i < w_.geometry.boxes.size(); ++i) {
            const BoxInput& b = w_.geometry.boxes[i];
            shape("box", "", vec(b.size * -0.5f) + ", " + vec(b.size * 0.5f), b.object_to_world,
                  dressing(mat(w_.box_material, i), ""));
        }
    }

    int csg_leaf_material(const csg::Leaf& l, std::size_t k = 0) const {
        const std::size_t i = std::size_t(l.source_prim) + k;
        return i < w_.csg_material.size() ? w_.csg_material[i] : 0;
    }

    /// Node n of tree t, its leaves in their materials.
    void csg_node(const csg::Tree& t, std::int32_t n, const std::string& indent) {
        const csg::Node& node = t.nodes()[std::size_t(n)];
        if (node.op == csg::Op::leaf) {
            const csg::Leaf& l = t.leaves()[std::size_t(node.a)];
            const int m = csg_leaf_material(l);
            const std::string extra = dressing(m, indent, false);
            const std::size_t src = std::size_t(l.source_prim);
            // The leaf's placement as the compiler had it, else the inverse of what it keeps.
            Affine to_world = l.world_to_object.inverse();
            if (src < w_.surfaces.csg.size() && !w_.surfaces.csg[src].triangle &&
                w_.surfaces.csg[src].index < w_.surfaces.csg_shapes.size())
                to_world = w_.surfaces.csg_shapes[w_.surfaces.csg[src].index].to_world;
            switch (l.kind) {
            case csg::LeafKind::sphere:
                shape("sphere", indent, "<0, 0, 0>, " + num(l.radius), to_world, extra);
                break;
            case csg::LeafKind::cylinder:
                shape("cylinder", indent,
                      vec({0, -0.5f * l.height, 0}) + ", " + vec({0, 0.5f * l.height, 0}) + ", " +
                          num(l.radius),
                      to_world, extra);
                break;
            case csg::LeafKind::box:
                shape("box", indent, vec(l.half_size * -1.0f) + ", " + vec(l.half_size), to_world,
                      extra);
                break;
            case csg::LeafKind::mesh:
            case csg::LeafKind::surface: {
                std::vector<const TriangleShading*> shading;
                for (std::size_t k = 0; k < l.triangles.size(); ++k) {
                    const std::size_t i = src + k;
                    const bool tri = i < w_.surfaces.csg.size() && w_.surfaces.csg[i].triangle &&
                                     w_.surfaces.csg[i].index < w_.surfaces.csg_triangles.size();
                    shading.push_back(
                        tri ? &w_.surfaces.csg_triangles[w_.surfaces.csg[i].index].shading
                            : nullptr);
                }
                // A closed mesh is a solid: POV-Ray tells inside from outside by the parity of
                // crossings along inside_vector.
                const std::string inside =
                    l.kind == csg::LeafKind::mesh ? indent + "  inside_vector <0.1, 0.2, 1>\n" : "";
                mesh2(l.triangles, shading, indent, inside + extra);
                break;
            }
            }
            return;
        }
        // pips' union is of volumes (no inner faces): POV-Ray's merge.
        const char* op = node.op == csg::Op::unite      ? "merge"
                         : node.op == csg::Op::subtract ? "difference"
                                                        : "intersection";
        out_ << indent << op << " {\n";
        csg_node(t, node.a, indent + "  ");
        csg_node(t, node.b, indent + "  ");
        out_ << indent << "}\n";
    }

    void csg_tree(const csg::Tree& t) {
        if (t.nodes().empty()) return;
        // The interior (index of refraction) of a transparent leaf goes on the whole tree, whose
        // parts POV-Ray gives it.
        int clear = -1;
        for (const csg::Leaf& l : t.leaves())
            if (transparent(csg_leaf_material(l))) clear = csg_leaf_material(l);
        out_ << "// CSG, " << t.leaves().size() << " leaves\n";
        // A lone leaf is wrapped too, so the interior has an object to go on.
        out_ << "union {\n";
        csg_node(t, t.root(), "  ");
        if (clear >= 0) out_ << "  interior { I" << clear << " }\n";
        out_ << "}\n";
    }

    const WorldInput& w_;
    const PovOptions& o_;
    std::ostringstream out_;
    std::vector<std::pair<float, float>> scale_;
    std::vector<PovTexture> textures_;
    std::map<std::tuple<const Texture*, float, float, float, int>, std::string> files_;
};

} // namespace

PovScene pov_scene(const WorldInput& world, const PovOptions& options) {
    return Writer(world, options).run();
}

std::filesystem::path write_pov(const WorldInput& world, const std::filesystem::path& dir,
                                const std::string& name, const PovOptions& options) {
    PovScene s = pov_scene(world, options);
    std::error_code ec;
    std::filesystem::create_directories(dir / options.texture_folder, ec);
    if (!std::filesystem::is_directory(dir / options.texture_folder))
        throw Error((dir / options.texture_folder).string() + ": cannot create the folder");
    for (const PovTexture& t : s.textures) write_png(t.image, (dir / t.file).string(), t.encoding);
    const std::filesystem::path pov = dir / (name + ".pov");
    write_atomically(pov.string(), [&](const std::string& temp) {
        std::ofstream f(temp, std::ios::binary);
        f.write(s.text.data(), std::streamsize(s.text.size()));
        f.close();
        if (!f) throw Error("cannot write '" + pov.string() + "'");
    });
    return pov;
}

} // namespace pips::scene
