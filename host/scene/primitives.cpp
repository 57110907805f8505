// primitives.cpp: the built-in meshes, tessellated exactly as docs/scene-format.md
// states (vertex order, seams, winding), plus area-weighted smooth normals.
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"

namespace clshade {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A (rows+1) x (cols+1) vertex grid, vertex (i, j) at index i * (cols + 1) + j (below
// 2^32: check_tessellation bounds the grid first).
uint32_t grid_index(int i, int j, int cols) { return uint32_t(uint64_t(i) * (uint64_t(cols) + 1) + uint64_t(j)); }

// A grid mesh: vertex (i, j) for i in [0, rows], j in [0, cols] is `vertex(i, j)` (its
// position and normal), at grid_index(i, j, cols); each quad (a, b, c, d) = (i,j),
// (i+1,j), (i+1,j+1), (i,j+1) gives triangles (a,b,c) and (a,c,d), except that with
// `poles` (a sphere, whose first and last rows are its poles) only the one with area.
template <typename F>
Mesh grid_mesh(std::string source, int rows, int cols, bool poles, F vertex) {
    Mesh m;
    m.source = std::move(source);
    for (int i = 0; i <= rows; ++i) {
        for (int j = 0; j <= cols; ++j) {
            const std::pair<glm::vec3, glm::vec3> v = vertex(i, j);
            m.positions.push_back(v.first);
            m.normals.push_back(v.second);
        }
    }
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
            uint32_t a = grid_index(i, j, cols), b = grid_index(i + 1, j, cols);
            uint32_t c = grid_index(i + 1, j + 1, cols), d = grid_index(i, j + 1, cols);
            if (!poles || i != rows - 1) m.triangles.emplace_back(a, b, c);
            if (!poles || i != 0) m.triangles.emplace_back(a, c, d);
        }
    }
    return m;
}

// Refuse a tessellation whose factors are below their minimum or whose triangle count
// exceeds kMaxPrimitiveTriangles, before any memory is taken.
void check_tessellation(const std::string& what, int a, int min_a, int b, int min_b, uint64_t triangles) {
    if (a < min_a || b < min_b) {
        throw InputError(what + ": " + std::to_string(a) + " x " + std::to_string(b) + " is too coarse; at least " +
                         std::to_string(min_a) + " x " + std::to_string(min_b));
    }
    if (triangles > kMaxPrimitiveTriangles) {
        throw InputError(what + ": " + std::to_string(a) + " x " + std::to_string(b) + " makes " +
                         std::to_string(triangles) + " triangles; a primitive may have at most " +
                         std::to_string(kMaxPrimitiveTriangles) + " (2^25)");
    }
}

}  // namespace

Mesh make_sphere(float radius, int segments, int rings) {
    check_tessellation("sphere segments x rings", segments, 3, rings, 2,
                       uint64_t(segments) * (2 * uint64_t(rings) - 2));
    // Ring i at polar angle pi*i/rings from +Y; segment j at azimuth 2*pi*j/segments
    // from +Z towards +X. The seam column j = segments repeats j = 0.
    const std::string source = "sphere(segments=" + std::to_string(segments) + ", rings=" + std::to_string(rings) + ")";
    return grid_mesh(source, rings, segments, true, [&](int i, int j) {
        double theta = kPi * i / rings, phi = 2.0 * kPi * j / segments;
        glm::vec3 n(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                    float(std::sin(theta) * std::cos(phi)));
        return std::make_pair(radius * n, n);
    });
}

Mesh make_torus(float major_radius, float minor_radius, int segments, int rings) {
    check_tessellation("torus segments x rings", segments, 3, rings, 3, 2 * uint64_t(segments) * uint64_t(rings));
    // Vertex (i, j): u = 2*pi*i/segments around +Y (from +Z towards +X), v = 2*pi*j/rings
    // around the tube (from the outer equator upwards).
    const std::string source = "torus(segments=" + std::to_string(segments) + ", rings=" + std::to_string(rings) + ")";
    return grid_mesh(source, segments, rings, false, [&](int i, int j) {
        double u = 2.0 * kPi * i / segments, v = 2.0 * kPi * j / rings;
        double r = major_radius + minor_radius * std::cos(v);
        return std::make_pair(
            glm::vec3(float(r * std::sin(u)), float(minor_radius * std::sin(v)), float(r * std::cos(u))),
            glm::vec3(float(std::cos(v) * std::sin(u)), float(std::sin(v)), float(std::cos(v) * std::cos(u))));
    });
}

Mesh make_plane(float size_x, float size_z, int divisions_x, int divisions_z) {
    check_tessellation("plane divisions", divisions_x, 1, divisions_z, 1,
                       2 * uint64_t(divisions_x) * uint64_t(divisions_z));
    // In y = 0 facing +Y; vertex (j, i) at x = -size_x/2 + size_x*i/divisions_x,
    // z = -size_z/2 + size_z*j/divisions_z, index j * (divisions_x + 1) + i.
    const std::string source =
        "plane(divisions=" + std::to_string(divisions_x) + "x" + std::to_string(divisions_z) + ")";
    return grid_mesh(source, divisions_z, divisions_x, false, [&](int j, int i) {
        return std::make_pair(glm::vec3(float(-0.5 * size_x + double(size_x) * i / divisions_x), 0.0f,
                                        float(-0.5 * size_z + double(size_z) * j / divisions_z)),
                              glm::vec3(0.0f, 1.0f, 0.0f));
    });
}

Mesh make_cube(float size) {
    Mesh m;
    m.source = "cube";
    // Faces in the order +X, -X, +Y, -Y, +Z, -Z; each has 4 vertices centre - u - v,
    // centre + u - v, centre + u + v, centre - u + v (u x v = normal) and triangles
    // (0,1,2), (0,2,3).
    const glm::vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const glm::vec3 us[6] = {{0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    float h = 0.5f * size;
    for (int f = 0; f < 6; ++f) {
        glm::vec3 n = normals[f], u = us[f], v = glm::cross(n, u);
        uint32_t base = uint32_t(m.positions.size());
        const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
        for (int k = 0; k < 4; ++k) {
            m.positions.push_back(h * (n + su[k] * u + sv[k] * v));
            m.normals.push_back(n);
        }
        m.triangles.emplace_back(base, base + 1, base + 2);
        m.triangles.emplace_back(base, base + 2, base + 3);
    }
    return m;
}

void compute_smooth_normals(Mesh& m) {
    std::vector<glm::dvec3> sum(m.positions.size(), glm::dvec3(0.0));
    for (const glm::uvec3& t : m.triangles) {
        if (t.x >= m.positions.size() || t.y >= m.positions.size() || t.z >= m.positions.size()) continue;
        glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
        // The cross product's length is twice the area: area weighting for free.
        glm::dvec3 n = glm::cross(b - a, c - a);
        // NaN/Inf or zero-area triangles are culled at render time; keep them out.
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) continue;
        for (int k = 0; k < 3; ++k) sum[t[k]] += n;
    }
    m.normals.resize(m.positions.size());
    for (size_t i = 0; i < sum.size(); ++i) {
        double len = glm::length(sum[i]);
        m.normals[i] = len > 0.0 ? glm::vec3(sum[i] / len) : glm::vec3(0.0f, 0.0f, 1.0f);
    }
}

}  // namespace clshade

namespace clshade {
namespace {

// The bits of a vector, for exact comparisons in maps.
std::array<uint32_t, 3> bits(const glm::vec3& v) {
    std::array<uint32_t, 3> b;
    std::memcpy(b.data(), &v, sizeof b);
    return b;
}

struct BitsHash {
    size_t operator()(const std::array<uint32_t, 3>& b) const {
        return (size_t(b[0]) * 0x9E3779B97F4A7C15ull) ^ (size_t(b[1]) * 0xC2B2AE3D27D4EB4Full) ^ size_t(b[2]);
    }
};

}  // namespace

void compute_crease_normals(Mesh& m, float crease_degrees) {
    const size_t nv = m.positions.size();
    // Each triangle's area-weighted face normal (twice the area) and its direction; a
    // degenerate or non-finite triangle (culled at render time) contributes nothing.
    std::vector<glm::dvec3> face(m.triangles.size()), unit(m.triangles.size());
    std::vector<char> valid(m.triangles.size(), 0);
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        const glm::uvec3& tri = m.triangles[t];
        if (tri.x >= nv || tri.y >= nv || tri.z >= nv) continue;
        glm::dvec3 a(m.positions[tri.x]), b(m.positions[tri.y]), c(m.positions[tri.z]);
        glm::dvec3 n = glm::cross(b - a, c - a);
        double len = glm::length(n);
        if (!(len > 0.0) || !std::isfinite(len)) continue;
        face[t] = n;
        unit[t] = n / len;
        valid[t] = 1;
    }
    // The triangles around each position (vertices at the same place are one corner,
    // whatever their index: a cube with split or shared vertices is the same cube).
    std::unordered_map<std::array<uint32_t, 3>, std::vector<uint32_t>, BitsHash> around;
    for (size_t t = 0; t < m.triangles.size(); ++t)
        if (valid[t])
            for (int k = 0; k < 3; ++k) around[bits(m.positions[m.triangles[t][k]])].push_back(uint32_t(t));
    // A corner's normal: the sum of the face normals around its position that lie within
    // the crease angle of its own face. Corners with the same position and normal share
    // one vertex; the others split.
    const double cos_crease = std::cos(glm::radians(double(crease_degrees))) - 1e-10;
    Mesh out;
    out.source = m.source;
    out.warnings = m.warnings;
    std::map<std::pair<uint32_t, std::array<uint32_t, 3>>, uint32_t> vertex;  // (old vertex, normal) -> new
    out.triangles.resize(m.triangles.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            uint32_t v = m.triangles[t][k];
            if (v >= nv) {
                out.triangles[t][k] = 0xFFFFFFFFu;  // out of range: left for validation to report
                continue;
            }
            glm::vec3 normal(0.0f, 0.0f, 1.0f);
            if (valid[t]) {
                glm::dvec3 sum(0.0);
                for (uint32_t u : around[bits(m.positions[v])])
                    if (glm::dot(unit[t], unit[u]) >= cos_crease) sum += face[u];
                normal = glm::vec3(glm::normalize(sum));
            }
            auto [it, fresh] = vertex.emplace(std::make_pair(v, bits(normal)), uint32_t(out.positions.size()));
            if (fresh) {
                out.positions.push_back(m.positions[v]);
                out.normals.push_back(normal);
                if (!m.colours.empty()) out.colours.push_back(m.colours[v]);
                if (!m.uvs.empty()) out.uvs.push_back(m.uvs[v]);
            }
            out.triangles[t][k] = it->second;
        }
    }
    m = std::move(out);
}

}  // namespace clshade
