// libFuzzer target: PLY bytes -> parsed mesh -> world-space triangle mesh (degenerate
// triangles dropped, normals and tangents built, area distribution for emission).
#include <cstdint>
#include <exception>
#include <string_view>
#include "core/resources.h"
#include "core/transform.h"
#include "shapes/ply_loader.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    musa::setMemoryLimit(uint64_t(256) << 20);  // big allocations are refused, not fuzzed
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    try {
        musa::PlyData ply = musa::parsePly(std::string_view(reinterpret_cast<const char *>(data), size));
        musa::TriangleMesh mesh(std::move(ply.mesh), musa::Transform());
        std::vector<float> weights(mesh.primitiveCount(), 1.0f);
        mesh.setSamplingWeights(weights);
    } catch (const std::exception &) {
    }
    return 0;
}
