// `musa raybench SCENE`: the raw incoherent rays/s Embree reaches on a scene's geometry,
// closest-hit and any-hit, one ray at a time and in packets of 8 (render/ray_probe.h).
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace musa {

struct RayBenchOptions {
    std::string scenePath;
    uint64_t rays = 8 << 20;
    int threads = 0;
    bool allowUnknownKeys = false;
};

/// Runs the four probes and prints a table on `out`; exit code 0, or 1 with a one-line
/// error on stderr.
int runRayBench(const RayBenchOptions &opts, std::FILE *out = stdout);

}  // namespace musa
