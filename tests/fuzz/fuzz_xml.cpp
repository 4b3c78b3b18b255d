// libFuzzer target: Mitsuba 3 XML scene text -> translated JSON -> scene objects (loading,
// validation, Embree build), without rendering. Relative paths resolve against
// scenes/mitsuba/, so seed scenes find what they include. Any exception is a clean
// rejection; a crash, sanitizer report, hang or leak is a bug.
#include <cstdint>
#include <exception>
#include <string>
#include "core/resources.h"
#include "loader/loader.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    musa::setMemoryLimit(uint64_t(256) << 20);  // big allocations are refused, not fuzzed
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    std::string text(reinterpret_cast<const char *>(data), size);
    musa::LoadOptions opts;
    opts.printWarnings = false;
    try {
        auto scene = musa::loadSceneFromString(text, MUSA_SOURCE_DIR "/scenes/mitsuba/fuzz-input.xml", opts);
    } catch (const std::exception &) {
    }
    return 0;
}
