// Pictures of an environment map's importance sampling (the spec's): `musa envmap-pdf`
// writes the sampling density as an image, `musa envmap-samples` marks drawn directions
// in red over the map.
#pragma once
#include <string>

namespace musa {

struct EnvmapDiagnosticOptions {
    std::string mapPath;   ///< a lat-long map (.exr, .hdr, .pfm)
    std::string output;    ///< the image to write
    float exposure = 0;    ///< stops, for 8-bit outputs
    /// The distribution the MIS path tracers sample (luminance above the map's mean).
    bool compensated = false;
    int count = 1000;      ///< samples to mark (envmap-samples)
};

/// The density per steradian. A PNG or JPEG shows it like a photograph of the map: the
/// median lit texel at 0.18 (mid-grey), so the sky and ground read and a sun clips to
/// white; float formats keep absolute values. Throws on a bad map or output.
void writeEnvmapPdf(const EnvmapDiagnosticOptions &o);
/// The map with `count` drawn directions (seed 53) marked red.
void writeEnvmapSamples(const EnvmapDiagnosticOptions &o);

}  // namespace musa
