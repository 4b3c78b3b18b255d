// libFuzzer target: OBJ text -> parsed mesh -> world-space triangle mesh (degenerate
// triangles dropped, normals and tangents built, area distribution for emission).
#include <cstdint>
#include <exception>
#include <string>
#include "core/resources.h"
#include "core/transform.h"
#include "shapes/obj_loader.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    musa::setMemoryLimit(uint64_t(256) << 20);  // big allocations are refused, not fuzzed
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    std::string text(reinterpret_cast<const char *>(data), size);
    try {
        musa::ObjData obj = musa::parseObj(std::move(text), "/nonexistent-musa-fuzz-dir");
        musa::TriangleMesh mesh(std::move(obj.mesh), musa::Transform(), &obj.faceMaterial);
        std::vector<float> weights(mesh.primitiveCount(), 1.0f);
        mesh.setSamplingWeights(weights);
    } catch (const std::exception &) {
    }
    return 0;
}
