// mesh_import.cpp: mesh files through assimp. The node hierarchy is flattened with
// each node's accumulated transform (normals by its inverse transpose), polygons are
// triangulated, points and lines dropped, the file's materials ignored. Parts without
// normals get area-weighted smooth normals.
#include <filesystem>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"

namespace clshade {
namespace {

glm::mat4 to_glm(const aiMatrix4x4& m) {
    // assimp is row-major (a1..a4 is the first row); glm is column-major.
    return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

void append_node(const aiScene* scene, const aiNode* node, const glm::mat4& parent, Mesh& out) {
    glm::mat4 world = parent * to_glm(node->mTransformation);
    glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(world)));
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const aiMesh* am = scene->mMeshes[node->mMeshes[k]];
        Mesh part;
        for (unsigned i = 0; i < am->mNumVertices; ++i) {
            const aiVector3D& p = am->mVertices[i];
            part.positions.emplace_back(world * glm::vec4(p.x, p.y, p.z, 1.0f));
            if (am->HasNormals()) {
                const aiVector3D& n = am->mNormals[i];
                glm::vec3 tn = normal_matrix * glm::vec3(n.x, n.y, n.z);
                float len = glm::length(tn);
                part.normals.push_back(len > 0.0f ? tn / len : glm::vec3(0, 0, 1));
            }
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
            const aiFace& face = am->mFaces[f];
            // Points and lines are dropped; triangulation left only triangles otherwise.
            if (face.mNumIndices != 3) continue;
            for (int i = 0; i < 3; ++i) {
                if (face.mIndices[i] >= am->mNumVertices) {
                    throw InputError(std::string("mesh \"") + am->mName.C_Str() + "\": face " + std::to_string(f) +
                                     " uses vertex " + std::to_string(face.mIndices[i]) + " but there are only " +
                                     std::to_string(am->mNumVertices));
                }
            }
            part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        if (!am->HasNormals()) compute_smooth_normals(part);
        uint32_t base = uint32_t(out.positions.size());
        out.positions.insert(out.positions.end(), part.positions.begin(), part.positions.end());
        out.normals.insert(out.normals.end(), part.normals.begin(), part.normals.end());
        for (const glm::uvec3& t : part.triangles) out.triangles.push_back(t + glm::uvec3(base));
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) append_node(scene, node->mChildren[c], world, out);
}

}  // namespace

Mesh load_mesh(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": mesh file not found");
    Assimp::Importer importer;
    // Keep degenerate and NaN triangles as they are: they are culled and counted.
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        std::string why = importer.GetErrorString();
        throw InputError(path + ": cannot read mesh" + (why.empty() ? std::string() : ": " + why));
    }
    Mesh mesh;
    mesh.source = path;
    try {
        append_node(scene, scene->mRootNode, glm::mat4(1.0f), mesh);
    } catch (const InputError& e) {
        throw InputError(path + ": " + e.what());
    }
    if (mesh.triangles.empty()) throw InputError(path + ": mesh has no triangles (it is empty or holds only points or lines)");
    return mesh;
}

}  // namespace clshade
