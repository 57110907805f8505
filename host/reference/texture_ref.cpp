// texture_ref.cpp: OpenGL 2.1's texture sampling (section 3.8.7 wrap modes, 3.8.8 level
// of detail, GL_LINEAR and GL_LINEAR_MIPMAP_LINEAR), plainly, in double.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "reference/reference.hpp"

namespace clshade {
namespace {

// A texel index wrapped into [0, size) (section 3.8.7, on integer indices).
int64_t wrap(int64_t i, int64_t size, uint32_t mode) {
    if (mode == CLS_WRAP_CLAMP_TO_EDGE) return std::clamp<int64_t>(i, 0, size - 1);
    if (mode == CLS_WRAP_MIRRORED_REPEAT) {
        int64_t m = ((i % (2 * size)) + 2 * size) % (2 * size);
        return m < size ? m : 2 * size - 1 - m;
    }
    return ((i % size) + size) % size;
}

// GL_LINEAR on one level: the 2x2 texels about (s * w - 1/2, t * h - 1/2), weighted by
// the fractions.
glm::dvec4 bilinear(const SceneBuffers& b, const ClsTexture& t, uint32_t level, glm::dvec2 st) {
    const int64_t w = std::max<int64_t>(1, int64_t(t.width) >> level),
                  h = std::max<int64_t>(1, int64_t(t.height) >> level);
    // Far outside [0, 1] float has no fraction left; the bound keeps the indices in range.
    if (!std::isfinite(st.x) || !std::isfinite(st.y)) st = glm::dvec2(0.0);
    const double u = std::clamp(st.x, -1e9, 1e9) * double(w) - 0.5, v = std::clamp(st.y, -1e9, 1e9) * double(h) - 0.5;
    const double fi = std::floor(u), fj = std::floor(v);
    const double alpha = u - fi, beta = v - fj;
    const int64_t i0 = wrap(int64_t(fi), w, t.wrap_s), i1 = wrap(int64_t(fi) + 1, w, t.wrap_s);
    const int64_t j0 = wrap(int64_t(fj), h, t.wrap_t), j1 = wrap(int64_t(fj) + 1, h, t.wrap_t);
    // Texel (i, j): four float words, or one word of four bytes (R first), c / 255.
    auto at = [&](int64_t i, int64_t j) {
        glm::dvec4 c;
        if (t.format == CLS_TEXELS_RGBA8) {
            const uint32_t word = b.texels[t.offset[level] + size_t(j * w + i)];
            for (int k = 0; k < 4; ++k) c[k] = double((word >> (8 * k)) & 0xFF) / 255.0;
        } else {
            float f[4];
            std::memcpy(f, &b.texels[t.offset[level] + 4 * size_t(j * w + i)], sizeof f);
            c = glm::dvec4(f[0], f[1], f[2], f[3]);
        }
        // sRGB (IEC 61966-2-1) to linear, the RGB only.
        for (int k = 0; t.srgb && k < 3; ++k)
            c[k] = c[k] <= 0.04045 ? c[k] / 12.92 : std::pow((std::max(c[k], 0.0) + 0.055) / 1.055, 2.4);
        return c;
    };
    return (1 - alpha) * (1 - beta) * at(i0, j0) + alpha * (1 - beta) * at(i1, j0) + (1 - alpha) * beta * at(i0, j1) +
           alpha * beta * at(i1, j1);
}

}  // namespace

double lod_ref(const glm::dmat4& clip_from_eye, const ClsView& view, double sx, double sy, const glm::dvec3 (&eye)[3],
               const glm::dvec2 (&uv)[3], double width, double height) {
    // With M's columns the vertices' clip (x, y, w), a point of the triangle at NDC
    // (X, Y) has barycentrics M^-1 q / (1 . M^-1 q), q = (X, Y, 1); so u = A.q / B.q with
    // A = u^T M^-1 and B = 1^T M^-1, and du/dX = (A.x B.q - A.q B.x) / (B.q)^2.
    glm::dmat3 m;
    for (int k = 0; k < 3; ++k) {
        const glm::dvec4 c = clip_from_eye * glm::dvec4(eye[k], 1.0);
        m[k] = glm::dvec3(c.x, c.y, c.w);
    }
    const glm::dmat3 inv = glm::inverse(m);
    const glm::dvec3 q(sx / view.half_w - 1.0, 1.0 - sy / view.half_h, 1.0);
    const glm::dvec3 B = glm::dvec3(1.0) * inv;
    const double bq = glm::dot(B, q);
    double d[2][2];  // d[coordinate][screen axis], in texels per pixel
    for (int c = 0; c < 2; ++c) {
        const glm::dvec3 A = glm::dvec3(uv[0][c], uv[1][c], uv[2][c]) * inv;
        const double aq = glm::dot(A, q), size = c == 0 ? width : height;
        // dX/dx = 1 / half_w, dY/dy = -1 / half_h.
        d[c][0] = size * (A.x * bq - aq * B.x) / (bq * bq) / view.half_w;
        d[c][1] = -size * (A.y * bq - aq * B.y) / (bq * bq) / view.half_h;
    }
    const double rho = std::max(std::hypot(d[0][0], d[1][0]), std::hypot(d[0][1], d[1][1]));
    return std::log2(rho);
}

glm::vec4 sample_ref(const SceneBuffers& b, const ClsTexture& t, glm::dvec2 st, double lambda) {
    // c = 0: GL_LINEAR magnification and GL_LINEAR_MIPMAP_LINEAR minification.
    if (!(lambda > 0.0)) return glm::vec4(bilinear(b, t, 0, st));
    const uint32_t q = t.levels - 1;
    if (lambda >= double(q)) return glm::vec4(bilinear(b, t, q, st));
    const uint32_t d1 = uint32_t(std::floor(lambda));
    const double frac = lambda - double(d1);
    return glm::vec4((1.0 - frac) * bilinear(b, t, d1, st) + frac * bilinear(b, t, d1 + 1, st));
}

}  // namespace clshade
