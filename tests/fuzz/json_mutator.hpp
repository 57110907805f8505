// json_mutator.hpp: a structure-aware libFuzzer mutator for the JSON harnesses (scene and
// jobs files). Byte mutations alone seldom keep JSON valid, and almost never delete, copy
// or retype a whole value, so half of the mutations parse the input and change one value
// of the document: a number to an interesting one (range limits, 0, negative, huge, tiny),
// a value to another type or to a word of the format, an array element or object key
// deleted or duplicated, a key added, one value copied over another. The other half, and
// any input that is not JSON, get libFuzzer's own byte mutations (with the -dict words).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace fuzz {

inline void collect_values(nlohmann::json& j, std::vector<nlohmann::json*>& out) {
    out.push_back(&j);
    if (j.is_structured())
        for (nlohmann::json& child : j) collect_values(child, out);
}

inline size_t mutate_json(uint8_t* data, size_t size, size_t max_size, unsigned seed,
                          const std::vector<std::string>& words) {
    std::minstd_rand rng(seed);
    if (rng() % 2 == 0) return LLVMFuzzerMutate(data, size, max_size);
    nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
    if (doc.is_discarded()) return LLVMFuzzerMutate(data, size, max_size);
    std::vector<nlohmann::json*> values;
    collect_values(doc, values);
    nlohmann::json& v = *values[rng() % values.size()];
    // Not 10000000, the jobs format's frame limit: a plan of that many frames takes over the
    // 10 s hang limit to build under the sanitizers (reported; by design for now).
    static const double numbers[] = {0,      -0.0,  1,     -1,    0.5,   2,    3,           4,      16,
                                     90,     128,   179.9, 180,   181,   1e-6, 1e-45,       3.4e38, 1e300,
                                     -1e300, 16384, 16385, 65536, 65537, 1e9,  4294967296.0};
    const std::string& word = words[rng() % words.size()];
    switch (rng() % 9) {
        case 0: {
            double d = numbers[rng() % (sizeof numbers / sizeof numbers[0])];
            if (std::abs(d) < 1e18 && d == std::floor(d))
                v = int64_t(d);
            else
                v = d;
            break;
        }
        case 1:
            if (v.is_number())
                v = v.get<double>() * (rng() % 2 ? 2.0 : 0.5) + (rng() % 2 ? 1 : -1);
            else
                v = int64_t(rng() % 100);
            break;
        case 2:
            v = word;
            break;
        case 3: {
            static const char* const literals[] = {"null", "true", "false",     "[]",
                                                   "{}",   "\"\"", "[0, 0, 0]", "[1, 1, 1, 0]"};
            v = nlohmann::json::parse(literals[rng() % 8]);
            break;
        }
        case 4:  // delete an element or a key
            if (v.is_array() && !v.empty())
                v.erase(rng() % v.size());
            else if (v.is_object() && !v.empty())
                v.erase(std::next(v.begin(), long(rng() % v.size())).key());
            break;
        case 5:  // duplicate an element
            if (v.is_array() && !v.empty()) {
                nlohmann::json copy = v[rng() % v.size()];
                v.push_back(std::move(copy));
            }
            break;
        case 6:  // add a key
            if (v.is_object()) {
                nlohmann::json copy = *values[rng() % values.size()];
                v[word] = std::move(copy);
            }
            break;
        default: {  // copy one value over another
            nlohmann::json copy = *values[rng() % values.size()];
            v = std::move(copy);
            break;
        }
    }
    std::string out = doc.dump(rng() % 4 == 0 ? 1 : -1);
    if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
    std::memcpy(data, out.data(), out.size());
    return out.size();
}

}  // namespace fuzz
