// shade_ref.cpp: stage 5 of the reference. Perspective-correct interpolation done the
// plain way: the eye ray through the pixel centre meets the triangle's plane in eye
// space, and the barycentrics of that point weight the vertex attributes; textured
// materials modulate the lit colour by the texel (texture_ref.cpp).
#include <algorithm>

#include "reference/reference.hpp"

namespace clshade {
namespace {

// Barycentrics of the point where the eye ray through pixel centre (sx, sy) meets
// triangle (a, b, c), all in eye space.
glm::dvec3 ray_barycentrics(const glm::dmat4& eye_from_clip, const ClsView& view, double sx, double sy,
                            const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    double ndc_x = sx / view.half_w - 1.0, ndc_y = 1.0 - sy / view.half_h;
    glm::dvec4 q = eye_from_clip * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
    glm::dvec3 dir = glm::dvec3(q) / q.w;  // a point on the near plane; the ray starts at the eye
    glm::dvec3 n = glm::cross(b - a, c - a);
    double t = glm::dot(n, a) / glm::dot(n, dir);
    glm::dvec3 p = t * dir;
    double nn = glm::dot(n, n);
    double wa = glm::dot(n, glm::cross(b - p, c - p)) / nn;
    double wb = glm::dot(n, glm::cross(c - p, a - p)) / nn;
    return glm::dvec3(wa, wb, 1.0 - wa - wb);
}

// A PBR material's fragment: the phong point and normal, the textures' texels each at
// its own level of detail, then pbr_ref.
glm::vec4 pbr_fragment_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                           const RefSetup& s, uint32_t id, int x, int y) {
    const ClsView& view = prepared.params;
    const ClsTriangleIn& t = b.triangles[id];
    const ClsObject& object = prepared.objects[t.object];
    const ClsMaterial& m = b.materials[object.material];
    const RefVertex* vs[3] = {&v[t.v0], &v[t.v1], &v[t.v2]};
    const glm::dvec3 eye[3] = {vs[0]->eye_pos, vs[1]->eye_pos, vs[2]->eye_pos};
    const glm::dvec2 uv[3] = {vs[0]->uv, vs[1]->uv, vs[2]->uv};
    const glm::dvec3 w =
        ray_barycentrics(glm::inverse(prepared.clip_from_eye), view, x + 0.5, y + 0.5, eye[0], eye[1], eye[2]);
    glm::dvec3 p(0.0), n(0.0);
    glm::dvec4 colour(0.0);
    glm::dvec2 st(0.0);
    for (int k = 0; k < 3; ++k) {
        p += w[k] * eye[k];
        n += w[k] * glm::dvec3(vs[k]->eye_normal);
        colour += w[k] * glm::dvec4(vs[k]->colour);
        st += w[k] * uv[k];
    }
    if (glm::length(n) > 0.0) n = glm::normalize(n);
    if (view.two_side && s.triangles[id].back) n = -n;
    // Slot k's texel: its transform applied to the coordinates (and to the vertices'
    // for the level of detail: an affine map commutes with the interpolation).
    auto texel = [&](int32_t index, int k) {
        const ClsTexture& tex = b.textures[size_t(index)];
        auto map = [&](const glm::dvec2& q) {
            const cls_float4 &r0 = m.uv_transform[k][0], &r1 = m.uv_transform[k][1];
            return glm::dvec2(r0.x * q.x + r0.y * q.y + r0.z, r1.x * q.x + r1.y * q.y + r1.z);
        };
        const glm::dvec2 mapped[3] = {map(uv[0]), map(uv[1]), map(uv[2])};
        return glm::dvec4(
            sample_ref(b, tex, map(st),
                       lod_ref(prepared.clip_from_eye, view, x + 0.5, y + 0.5, eye, mapped, tex.width, tex.height)));
    };
    PbrInputs in;
    in.base = glm::dvec4(m.diffuse.x, m.diffuse.y, m.diffuse.z, m.diffuse.w);
    if (object.colour_material) in.base *= colour;
    if (m.texture >= 0) in.base *= texel(m.texture, CLS_SLOT_BASE_COLOUR);
    in.metallic = m.metallic;
    in.roughness = m.roughness;
    if (m.metallic_roughness_texture >= 0) {
        const glm::dvec4 mr = texel(m.metallic_roughness_texture, CLS_SLOT_METALLIC_ROUGHNESS);
        in.metallic *= mr.b;
        in.roughness *= mr.g;
    }
    in.emissive = glm::dvec3(m.emission.x, m.emission.y, m.emission.z);
    if (m.emissive_texture >= 0) in.emissive *= glm::dvec3(texel(m.emissive_texture, CLS_SLOT_EMISSIVE));
    if (m.occlusion_texture >= 0)
        in.occlusion = 1.0 + m.occlusion_strength * (texel(m.occlusion_texture, CLS_SLOT_OCCLUSION).r - 1.0);
    return pbr_ref(p, n, in, prepared.lights, view);
}

}  // namespace

glm::vec4 fragment_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                       const RefSetup& s, uint32_t id, int x, int y) {
    const ClsView& view = prepared.params;
    const ClsTriangleIn& t = b.triangles[id];
    const RefVertex *va = &v[t.v0], *vb = &v[t.v1], *vc = &v[t.v2];
    const bool flip = view.two_side && s.triangles[id].back;
    const uint32_t shading = prepared.objects[t.object].shading;
    if (material_pbr(b.materials[prepared.objects[t.object].material]))
        return pbr_fragment_ref(prepared, b, v, s, id, x, y);
    const int32_t texture = b.materials[prepared.objects[t.object].material].texture;
    const glm::dmat4 eye_from_clip = glm::inverse(prepared.clip_from_eye);
    if (shading == CLS_SHADE_FLAT && texture < 0) return s.triangles[id].flat.colour;
    glm::dvec3 w = ray_barycentrics(eye_from_clip, view, x + 0.5, y + 0.5, va->eye_pos, vb->eye_pos, vc->eye_pos);
    RefLit lit;
    if (shading == CLS_SHADE_FLAT) {
        lit = s.triangles[id].flat;
    } else if (shading == CLS_SHADE_GOURAUD) {
        // The clamped sum and (for texturing) its two parts, each interpolated.
        const RefLit &la = flip ? va->back : va->front, &lb = flip ? vb->back : vb->front,
                     &lc = flip ? vc->back : vc->front;
        lit.colour = glm::vec4(w.x * glm::dvec4(la.colour) + w.y * glm::dvec4(lb.colour) + w.z * glm::dvec4(lc.colour));
        lit.primary =
            glm::vec4(w.x * glm::dvec4(la.primary) + w.y * glm::dvec4(lb.primary) + w.z * glm::dvec4(lc.primary));
        lit.secondary =
            glm::vec3(w.x * glm::dvec3(la.secondary) + w.y * glm::dvec3(lb.secondary) + w.z * glm::dvec3(lc.secondary));
    } else {
        glm::dvec3 p = w.x * glm::dvec3(va->eye_pos) + w.y * glm::dvec3(vb->eye_pos) + w.z * glm::dvec3(vc->eye_pos);
        glm::dvec3 n =
            w.x * glm::dvec3(va->eye_normal) + w.y * glm::dvec3(vb->eye_normal) + w.z * glm::dvec3(vc->eye_normal);
        if (glm::length(n) > 0.0) n = glm::normalize(n);
        if (flip) n = -n;
        glm::dvec4 colour = w.x * glm::dvec4(va->colour) + w.y * glm::dvec4(vb->colour) + w.z * glm::dvec4(vc->colour);
        const ClsMaterial m = material_ref(prepared.objects[t.object], b, glm::vec4(colour));
        lit = light_split_ref(glm::vec3(p), glm::vec3(n), m, prepared.lights, view);
    }
    if (texture < 0) return lit.colour;
    // GL_MODULATE with GL_SEPARATE_SPECULAR_COLOR: texel x primary + secondary.
    const ClsTexture& tex = b.textures[size_t(texture)];
    const glm::dvec3 eye[3] = {va->eye_pos, vb->eye_pos, vc->eye_pos};
    const glm::dvec2 uv[3] = {va->uv, vb->uv, vc->uv};
    const glm::dvec2 st = w.x * uv[0] + w.y * uv[1] + w.z * uv[2];
    const double lambda = lod_ref(prepared.clip_from_eye, view, x + 0.5, y + 0.5, eye, uv, tex.width, tex.height);
    const glm::vec4 texel = sample_ref(b, tex, st, lambda);
    return glm::vec4(glm::clamp(glm::vec3(texel) * glm::vec3(lit.primary) + lit.secondary, 0.0f, 1.0f),
                     texel.a * lit.primary.a);
}

bool alpha_discard_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                       const RefSetup& s, uint32_t id, int x, int y) {
    const float cutoff = b.materials[prepared.objects[b.triangles[id].object].material].alpha_cutoff;
    return cutoff >= 0.0f && fragment_ref(prepared, b, v, s, id, x, y).a < cutoff;
}

Image shade_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v, const RefSetup& s,
                const RefVisibility& vis) {
    const ClsView& view = prepared.params;
    Image out(int(view.width), int(view.height), 4);
    for (uint32_t y = 0; y < view.height; ++y) {
        for (uint32_t x = 0; x < view.width; ++x) {
            uint32_t id = vis.tri[size_t(y) * view.width + x];
            glm::vec4 c(view.background.x, view.background.y, view.background.z, view.background.w);
            if (id != CLS_NO_TRIANGLE) c = fragment_ref(prepared, b, v, s, id, int(x), int(y));
            for (int k = 0; k < 4; ++k) out.at(int(x), int(y), k) = c[k];
        }
    }
    return out;
}

Image resolve_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                  const RefSetup& s, const std::vector<RefVisibility>& samples) {
    const ClsView& view = prepared.params;
    const glm::vec4 background(view.background.x, view.background.y, view.background.z, view.background.w);
    Image out(int(view.width), int(view.height), 4);
    for (uint32_t y = 0; y < view.height; ++y) {
        for (uint32_t x = 0; x < view.width; ++x) {
            const size_t p = size_t(y) * view.width + x;
            // Each triangle's fragment once per pixel, at its centre.
            std::vector<std::pair<uint32_t, glm::vec4>> shaded;
            glm::vec4 sum(0.0f);
            for (const RefVisibility& sample : samples) {
                const uint32_t id = sample.tri[p];
                glm::vec4 c = background;
                if (id != CLS_NO_TRIANGLE) {
                    auto at = std::find_if(shaded.begin(), shaded.end(), [&](const auto& e) { return e.first == id; });
                    if (at == shaded.end())
                        at = shaded.insert(shaded.end(), {id, fragment_ref(prepared, b, v, s, id, int(x), int(y))});
                    c = at->second;
                }
                sum += c;
            }
            for (int k = 0; k < 4; ++k) out.at(int(x), int(y), k) = sum[k] / float(samples.size());
        }
    }
    return out;
}

void extras_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v, const RefSetup& s,
                const RefVisibility& vis, const Outputs& want, Frame& out) {
    const ClsView& view = prepared.params;
    const int w = int(view.width), h = int(view.height);
    glm::dmat4 eye_from_clip = glm::inverse(prepared.clip_from_eye);
    if (want.object) out.object.assign(size_t(w) * h, CLS_NO_TRIANGLE);
    if (want.eye_distance) out.eye_distance = Image(w, h, 1);
    if (want.normal_eye) out.normal_eye = Image(w, h, 3);
    if (want.normal_world) out.normal_world = Image(w, h, 3);
    if (want.barycentric) out.barycentric = Image(w, h, 3);
    if (want.position_eye) out.position_eye = Image(w, h, 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            uint32_t id = vis.tri[size_t(y) * w + x];
            if (id == CLS_NO_TRIANGLE) continue;
            const ClsTriangleIn& t = b.triangles[id];
            const RefVertex *va = &v[t.v0], *vb = &v[t.v1], *vc = &v[t.v2];
            glm::dvec3 bw =
                ray_barycentrics(eye_from_clip, view, x + 0.5, y + 0.5, va->eye_pos, vb->eye_pos, vc->eye_pos);
            glm::dvec3 p =
                bw.x * glm::dvec3(va->eye_pos) + bw.y * glm::dvec3(vb->eye_pos) + bw.z * glm::dvec3(vc->eye_pos);
            glm::dvec3 n = bw.x * glm::dvec3(va->eye_normal) + bw.y * glm::dvec3(vb->eye_normal) +
                           bw.z * glm::dvec3(vc->eye_normal);
            if (glm::length(n) > 0.0) n = glm::normalize(n);
            if (view.two_side && s.triangles[id].back) n = -n;
            glm::dvec3 nw = prepared.world_from_eye * n;
            size_t i = size_t(y) * w + x;
            if (want.object) out.object[i] = prepared.objects[t.object].scene_object;
            if (want.eye_distance) out.eye_distance.pixels[i] = float(glm::length(p));
            for (int c = 0; c < 3; ++c) {
                if (want.normal_eye) out.normal_eye.pixels[i * 3 + c] = float(n[c]);
                if (want.normal_world) out.normal_world.pixels[i * 3 + c] = float(nw[c]);
                if (want.barycentric) out.barycentric.pixels[i * 3 + c] = float(bw[c]);
                if (want.position_eye) out.position_eye.pixels[i * 3 + c] = float(p[c]);
            }
        }
    }
}

}  // namespace clshade
