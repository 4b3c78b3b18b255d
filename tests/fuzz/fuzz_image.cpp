// libFuzzer target: image file bytes -> decoded RGB image. The first input byte picks the
// extension the bytes are decoded under (used when no magic bytes decide the format).
#include <cstdint>
#include <exception>
#include <string>
#include "core/resources.h"
#include "core/image.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    musa::setMemoryLimit(uint64_t(256) << 20);  // big allocations are refused, not fuzzed
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static const char *const kExt[] = {".png", ".jpg", ".hdr", ".exr", ".pfm", ".bmp"};
    if (size == 0) return 0;
    std::string ext = kExt[data[0] % 6];
    std::string bytes(reinterpret_cast<const char *>(data) + 1, size - 1);
    try {
        musa::Image img = musa::Image::decode(bytes, ext);
        (void)img;
    } catch (const std::exception &) {
    }
    return 0;
}
