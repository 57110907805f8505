// lighting_ref.cpp: OpenGL 2.1 section 2.14.1, written term by term in the order of
//   c = e + a_m*a_global + sum_i att_i * spot_i * [a_m*a_li + max(n.L_i,0)*d_m*d_li
//                                                  + f_i * max(n.h_i,0)^s * s_m*s_li]
#include <algorithm>
#include <cmath>

#include "reference/reference.hpp"

namespace clshade {
namespace {

glm::vec3 rgb(const cls_float4& c) { return glm::vec3(c.x, c.y, c.z); }

}  // namespace

ClsMaterial material_ref(const ClsObject& o, const SceneBuffers& b, const glm::vec4& colour) {
    ClsMaterial m = b.materials[o.material];
    if (o.colour_material) m.ambient = m.diffuse = cls_make_float4(colour.r, colour.g, colour.b, colour.a);
    return m;
}

glm::vec4 light_ref(const glm::vec3& p, const glm::vec3& n, const ClsMaterial& m, const std::vector<ClsLight>& lights,
                    const ClsView& view) {
    return light_split_ref(p, n, m, lights, view).colour;
}

RefLit light_split_ref(const glm::vec3& p, const glm::vec3& n, const ClsMaterial& m,
                       const std::vector<ClsLight>& lights, const ClsView& view) {
    // Emission and the material's ambient times the global ambient. The sum and its two
    // parts are accumulated apart, so that the sum does not depend on the parts.
    glm::vec3 colour = rgb(m.emission) + rgb(m.ambient) * rgb(view.global_ambient);
    glm::vec3 primary = colour, secondary(0.0f);
    for (const ClsLight& light : lights) {
        // L: unit vector from the point towards the light; d: distance to it.
        glm::vec3 L;
        float attenuation = 1.0f;
        if (light.position.w == 0.0f) {
            L = glm::normalize(rgb(light.position));
        } else {
            glm::vec3 to_light = rgb(light.position) / light.position.w - p;
            float d = glm::length(to_light);
            L = to_light / d;
            attenuation = 1.0f / (light.k0 + light.k1 * d + light.k2 * d * d);
        }
        // Spotlight: cosine between the light's axis and the light-to-point direction.
        float spot = 1.0f;
        if (light.is_spot) {
            float c = glm::dot(-L, rgb(light.spot_direction));
            spot = c >= light.spot_cos_cutoff ? std::pow(std::max(c, 0.0f), light.spot_exponent) : 0.0f;
        }
        glm::vec3 ambient = rgb(m.ambient) * rgb(light.ambient);
        float n_dot_l = glm::dot(n, L);
        glm::vec3 diffuse = std::max(n_dot_l, 0.0f) * rgb(m.diffuse) * rgb(light.diffuse);
        // Specular only for light from the front of the surface (f_i).
        glm::vec3 specular(0.0f);
        if (n_dot_l > 0.0f) {
            glm::vec3 V = view.local_viewer ? glm::normalize(-p) : glm::vec3(0, 0, 1);
            glm::vec3 h = glm::normalize(L + V);
            specular = std::pow(std::max(glm::dot(n, h), 0.0f), m.shininess) * rgb(m.specular) * rgb(light.specular);
        }
        colour += attenuation * spot * (ambient + diffuse + specular);
        primary += attenuation * spot * (ambient + diffuse);
        secondary += attenuation * spot * specular;
    }
    const float alpha = glm::clamp(m.diffuse.w, 0.0f, 1.0f);
    RefLit lit;
    lit.colour = glm::vec4(glm::clamp(colour, 0.0f, 1.0f), alpha);
    lit.primary = glm::vec4(glm::clamp(primary, 0.0f, 1.0f), alpha);
    lit.secondary = glm::clamp(secondary, 0.0f, 1.0f);
    return lit;
}

}  // namespace clshade
