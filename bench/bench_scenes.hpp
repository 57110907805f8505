// bench_scenes.hpp: the bench's fixed scenes, generated at bench time (nothing large is
// committed): the real 2CylinderEngine from assimp-testmodels, a UV sphere of about
// 1M (or 10M) triangles, and a few meshes over a tessellated plane under 8 (or N)
// lights of mixed types.
#pragma once

#include <string>

#include <clshade/scene.hpp>

namespace bench {

clshade::Scene engine_scene(int width, int height);                        // 3 lights
clshade::Scene sphere_scene(int width, int height, int approx_triangles);  // 2 lights
clshade::Scene lights_scene(int width, int height, int num_lights);        // directional, point, spot
// A model file as `clshade render MODEL` draws it (its own materials, framed, the default
// rig) at width x height; textured = false keeps the file's materials but drops their
// textures.
clshade::Scene model_scene(const std::string& path, int width, int height, bool textured);
// The same scene with every material PBR (the PBR rows against the Blinn-Phong ones):
// base colour = the diffuse colour and texture, metallic 0.5, roughness 0.4, the base
// colour texture also as the metallic-roughness texture (a second, linear, texture).
clshade::Scene pbr_scene(clshade::Scene s);

}  // namespace bench
