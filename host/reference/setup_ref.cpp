// setup_ref.cpp: stage 2 of the reference: the shared setup rule per triangle, pieces
// appended in scene order, and the flat colour lit at the eye-space centroid.
#include "reference/reference.hpp"

namespace clshade {

RefSetup setup_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v) {
    RefSetup s;
    s.triangles.resize(b.triangles.size());
    for (size_t t = 0; t < b.triangles.size(); ++t) {
        const ClsTriangleIn& tri = b.triangles[t];
        ClsClipVert c[3] = {v[tri.v0].clip, v[tri.v1].clip, v[tri.v2].clip};
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int count, split, back;
        RefTriangle& r = s.triangles[t];
        r.category = cls_setup_triangle(c, uint32_t(t), &prepared.params, pieces, &count, &split, &back);
        r.back = back;
        r.split = split;
        s.pieces.insert(s.pieces.end(), pieces, pieces + count);
        if (r.category != CLS_SETUP_DRAWN || prepared.objects[tri.object].shading != CLS_SHADE_FLAT) continue;
        // Flat: the geometric normal of the counter-clockwise winding at the centroid.
        const glm::vec3 &p0 = v[tri.v0].eye_pos, &p1 = v[tri.v1].eye_pos, &p2 = v[tri.v2].eye_pos;
        glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
        if (glm::length(n) > 0.0f) n = glm::normalize(n);
        if (r.back && prepared.params.two_side) n = -n;
        const glm::vec4 mean_colour = (v[tri.v0].colour + v[tri.v1].colour + v[tri.v2].colour) / 3.0f;
        const ClsMaterial m = material_ref(prepared.objects[tri.object], b, mean_colour);
        r.flat = light_split_ref((p0 + p1 + p2) / 3.0f, n, m, prepared.lights, prepared.params);
    }
    return s;
}

}  // namespace clshade
