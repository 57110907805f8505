// vertex_ref.cpp: stage 1 of the reference, one loop iteration per vertex.
#include "reference/reference.hpp"

namespace clshade {
namespace {

glm::mat4 mat(const cls_float4 (&c)[4]) {
    glm::mat4 m;
    for (int i = 0; i < 4; ++i) m[i] = glm::vec4(c[i].x, c[i].y, c[i].z, c[i].w);
    return m;
}

}  // namespace

std::vector<RefVertex> vertex_ref(const PreparedView& prepared, const SceneBuffers& b) {
    std::vector<RefVertex> out(b.vertices.size());
    for (size_t i = 0; i < b.vertices.size(); ++i) {
        const ClsVertexIn& v = b.vertices[i];
        const ClsObject& o = prepared.objects[v.object];
        RefVertex& r = out[i];
        // Clip position: the shared position path (coverage must match bit for bit).
        r.clip = cls_clip_position(&o, v.px, v.py, v.pz);
        // Eye-space position and normal (inverse transpose), renormalised.
        r.eye_pos = glm::vec3(mat(o.eye_from_object) * glm::vec4(v.px, v.py, v.pz, 1.0f));
        glm::vec3 n = glm::mat3(mat(o.normal_from_object)) * glm::vec3(v.nx, v.ny, v.nz);
        r.eye_normal = glm::length(n) > 0.0f ? glm::normalize(n) : n;
        const ClsVertexAttr& a = b.vertex_attrs[i];
        r.colour = glm::vec4(a.colour.x, a.colour.y, a.colour.z, a.colour.w);
        r.uv = glm::vec2(a.u, a.v);
        // Gouraud: light the vertex (and its back side for two-sided lighting).
        if (o.shading == CLS_SHADE_GOURAUD) {
            const ClsMaterial m = material_ref(o, b, r.colour);
            r.front = light_split_ref(r.eye_pos, r.eye_normal, m, prepared.lights, prepared.params);
            if (prepared.params.two_side)
                r.back = light_split_ref(r.eye_pos, -r.eye_normal, m, prepared.lights, prepared.params);
        }
    }
    return out;
}

}  // namespace clshade
