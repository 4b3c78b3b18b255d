#include "tools/envmap_diagnostics.h"
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>
#include "core/light_context.h"
#include "core/rng.h"
#include "lights/environment_map.h"
#include "samplers/sampler.h"

namespace musa {

void writeEnvmapPdf(const EnvmapDiagnosticOptions &o) {
    auto img = std::make_shared<Image>(Image::read(o.mapPath));
    EnvironmentMap env(img, 1, Transform());
    Image pdf = env.pdfImage(o.compensated);
    if (isEightBitImageExtension(fileExtension(o.output))) {
        std::vector<float> lit;
        for (const auto &c : pdf.pixels())
            if (c.r > 0) lit.push_back(c.r);
        if (!lit.empty()) {
            std::nth_element(lit.begin(), lit.begin() + long(lit.size() / 2), lit.end());
            float k = 0.18f / lit[lit.size() / 2];
            for (auto &c : pdf.pixels()) c = c * k;
        }
    }
    pdf.write(o.output, o.exposure);  // the exposure applies to 8-bit images only
}

void writeEnvmapSamples(const EnvmapDiagnosticOptions &o) {
    auto img = std::make_shared<Image>(Image::read(o.mapPath));
    EnvironmentMap env(img, 1, Transform());
    Image out = *img;
    float mult = std::exp2(o.exposure);
    for (auto &c : out.pixels()) c = c * mult;
    PCG32 rng(kDefaultSeed, 1);
    for (int i = 0; i < o.count; ++i) {
        LightSample ls;
        if (!env.sample(LightContext(Vec3f(0), Vec3f(0), o.compensated), rng.next2D(), 0, ls)) continue;
        Vec2f uv = EnvironmentMap::directionToUV(ls.wi);
        int x = std::min(out.width() - 1, int(uv.x * out.width()));
        int y = std::min(out.height() - 1, int(uv.y * out.height()));
        out.at(x, y) = Color3(1, 0, 0);
    }
    out.write(o.output);
}

}  // namespace musa
