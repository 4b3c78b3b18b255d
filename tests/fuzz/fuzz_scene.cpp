// libFuzzer target: scene text -> scene objects (loading, validation, Embree build),
// without rendering. Built three times: fuzz_scene reads the text as darts JSON, fuzz_xml (with
// MUSA_FUZZ_SCENE naming an .xml file) as Mitsuba 3 XML and fuzz_gltf (a .gltf file) as
// glTF, text or binary (by its first bytes), through the importers. Relative
// paths resolve against the named file's folder, so seed scenes find their meshes,
// textures and includes. Any exception is a clean rejection; a crash, sanitizer report,
// hang or leak is a bug.
#include <cstdint>
#include <exception>
#include <string>
#include "core/resources.h"
#include "loader/loader.h"

#ifndef MUSA_FUZZ_SCENE
#define MUSA_FUZZ_SCENE MUSA_SOURCE_DIR "/scenes/fuzz-input.json"
#endif

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    musa::setMemoryLimit(uint64_t(256) << 20);  // big allocations are refused, not fuzzed
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    std::string text(reinterpret_cast<const char *>(data), size);
    musa::LoadOptions opts;
    opts.printWarnings = false;
    try {
        auto scene = musa::loadSceneFromString(text, MUSA_FUZZ_SCENE, opts);
    } catch (const std::exception &) {
    }
    return 0;
}
