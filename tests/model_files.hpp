// model_files.hpp: what test_framing.cpp and test_model_files.cpp share: the models of
// assimp-testmodels, the scratch folder both write their model and scene files into, and
// vectors compared within a distance.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <glm/glm.hpp>

namespace test::model_files {

inline const std::string kModels = "/usr/share/assimp/models";

inline std::filesystem::path dir() {
    std::filesystem::path p = std::filesystem::path(CLSHADE_TEST_TMP) / "framing";
    std::filesystem::create_directories(p);
    return p;
}

inline std::string write(const std::string& name, const std::string& text) {
    std::filesystem::path p = dir() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

inline bool near(glm::vec3 a, glm::vec3 b, float eps = 1e-5f) { return glm::length(a - b) <= eps; }

}  // namespace test::model_files
