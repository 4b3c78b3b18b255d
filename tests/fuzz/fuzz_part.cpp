// libFuzzer target: EXR bytes -> a part of a render (job/merge.h: the header's record, the
// sums and counts) -> merges with itself and with a valid part of the same size, which
// must fail or succeed with an exception, never crash. The reader takes a file, so each
// input is written to one of this process's own.
#include <unistd.h>
#include <algorithm>
#include <climits>
#include <cstdint>
#include <exception>
#include <fstream>
#include <string>
#include "core/resources.h"
#include "job/merge.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
    musa::setMemoryLimit(uint64_t(256) << 20);  // big allocations are refused, not fuzzed
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static const std::string path = "/tmp/musa-fuzz-part-" + std::to_string(getpid()) + ".exr";
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(data), std::streamsize(size));
    }
    try {
        musa::RenderPart part = musa::readRenderPart(path);
        musa::PartMerger merger(part.record.sampleBegin);
        merger.add(part);
        try {
            merger.add(part);  // overlaps itself
        } catch (const std::exception &) {
        }
        // The part's range again, just after itself (where that fits in an int).
        musa::RenderPart next = part;
        int64_t span = int64_t(next.record.end()) - next.record.sampleBegin, end = int64_t(part.record.end()) + span;
        if (end <= INT32_MAX) {
            next.record.sampleBegin = part.record.end();
            next.record.sampleEnd = int(end);
            next.record.targetSpp = std::max(next.record.targetSpp, next.record.sampleEnd);
            try {
                merger.add(next);
            } catch (const std::exception &) {
            }
        }
        musa::RenderPart merged = merger.take();
        (void)merged.film.image();
    } catch (const std::exception &) {
    }
    return 0;
}
