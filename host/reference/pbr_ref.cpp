// pbr_ref.cpp: glTF 2.0's metallic-roughness BRDF (the specification's Appendix B) under
// OpenGL's lights, term by term as the specification writes it, in double:
//   f = (1 - F) c_diff / pi + F D V,  c = emissive + occlusion (c_diff + F0) A
//                                         + sum_i att_i spot_i pi max(N.L, 0) f_i
// (docs/scene-format.md, "PBR materials", has the light units and the ambient term).
#include <algorithm>
#include <cmath>

#include "reference/reference.hpp"

namespace clshade {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dvec3 rgb(const cls_float4& c) { return glm::dvec3(c.x, c.y, c.z); }

// The specification's functions, with alpha = roughness^2.
glm::dvec3 fresnel_schlick(const glm::dvec3& f0, double v_dot_h) {
    return f0 + (1.0 - f0) * std::pow(1.0 - v_dot_h, 5);
}

double trowbridge_reitz(double alpha, double n_dot_h) {
    const double a2 = alpha * alpha, q = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 > 0.0 ? a2 / (kPi * q * q) : 0.0;  // a mirror's punctual highlight has no area
}

double smith_height_correlated(double alpha, double n_dot_l, double n_dot_v) {
    const double a2 = alpha * alpha;
    const double den = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2) +
                       n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return den > 0.0 ? 0.5 / den : 0.0;
}

}  // namespace

glm::vec4 pbr_ref(const glm::dvec3& p, const glm::dvec3& n, const PbrInputs& in, const std::vector<ClsLight>& lights,
                  const ClsView& view) {
    const double metallic = std::clamp(in.metallic, 0.0, 1.0), roughness = std::clamp(in.roughness, 0.0, 1.0);
    const glm::dvec3 base(in.base);
    const glm::dvec3 c_diff = glm::mix(base, glm::dvec3(0.0), metallic);
    const glm::dvec3 f0 = glm::mix(glm::dvec3(0.04), base, metallic);
    const double alpha = roughness * roughness;
    const glm::dvec3 V = glm::normalize(-p);
    const double n_dot_v = std::clamp(glm::dot(n, V), 0.0, 1.0);
    glm::dvec3 ambient = rgb(view.global_ambient), direct(0.0);
    for (const ClsLight& light : lights) {
        glm::dvec3 L;
        double attenuation = 1.0;
        if (light.position.w == 0.0f) {
            L = glm::normalize(rgb(light.position));
        } else {
            const glm::dvec3 to_light = rgb(light.position) / double(light.position.w) - p;
            const double d = glm::length(to_light);
            L = to_light / d;
            attenuation = 1.0 / (light.k0 + light.k1 * d + light.k2 * d * d);
        }
        if (light.is_spot) {
            const double c = glm::dot(-L, rgb(light.spot_direction));
            attenuation *= c >= light.spot_cos_cutoff ? std::pow(std::max(c, 0.0), double(light.spot_exponent)) : 0.0;
        }
        ambient += attenuation * rgb(light.ambient);
        const double n_dot_l = std::clamp(glm::dot(n, L), 0.0, 1.0);
        if (n_dot_l <= 0.0) continue;
        const glm::dvec3 H = glm::normalize(L + V);
        const double n_dot_h = std::clamp(glm::dot(n, H), 0.0, 1.0), v_dot_h = std::clamp(glm::dot(V, H), 0.0, 1.0);
        const glm::dvec3 F = fresnel_schlick(f0, v_dot_h);
        const glm::dvec3 f_diffuse = (1.0 - F) * c_diff / kPi;
        const glm::dvec3 f_specular =
            F * trowbridge_reitz(alpha, n_dot_h) * smith_height_correlated(alpha, n_dot_l, n_dot_v);
        // A light of diffuse colour d gives irradiance pi d: a white Lambertian surface facing it reflects d.
        direct += attenuation * kPi * n_dot_l * (f_diffuse * rgb(light.diffuse) + f_specular * rgb(light.specular));
    }
    const glm::dvec3 c = in.emissive + in.occlusion * (c_diff + f0) * ambient + direct;
    return glm::vec4(glm::clamp(glm::vec3(c), 0.0f, 1.0f), glm::clamp(float(in.base.a), 0.0f, 1.0f));
}

}  // namespace clshade
