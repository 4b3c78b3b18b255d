// Intel Open Image Denoise (OIDN 2), loaded at run time: musa builds and runs without it,
// and uses the runtime the PyPI wheel `pyoidn` carries (Debian does not package OIDN).
// musa declares the few C functions it calls itself (render/oidn.cpp), so no OIDN header
// is needed either.
//
// The library is looked for, in order: the file MUSA_OIDN_LIBRARY names; pyoidn in the
// build's virtual environment (build/venv, beside the binary's build folder); the
// system's library path (libOpenImageDenoise.so.2).
//
// Denoising follows Cycles' "accurate" mode: the albedo and the normal are first
// denoised each by its own RT filter (OIDN's prefiltering of auxiliary images), then the
// colour by an HDR RT filter with those clean features (cleanAux). Escaped rays have
// albedo 1 and normal 0, OIDN's convention for "no surface"; through mirrors and glass the
// features are those of what is seen in them (render/gbuffer.h), so refractions are kept.
#pragma once
#include <atomic>
#include <string>
#include "core/image.h"

namespace musa {

struct OidnOptions {
    int threads = 0;                             ///< 0: all cores (OIDN's default)
    const std::atomic<bool> *cancel = nullptr;   ///< set: the filter stops (an exception)
};

/// Whether the library can be loaded; `why` gets the one-line reason when not.
bool oidnAvailable(std::string *why = nullptr);
/// Which library file was loaded (after a successful oidnAvailable or oidnDenoise).
std::string oidnLibraryPath();

/// The denoised colour. Throws std::runtime_error with one line: the library is missing
/// (and how to install it), fails to load or to run, or the images differ in size.
Image oidnDenoise(const Image &color, const Image &albedo, const Image &normal, const OidnOptions &opts = {});

}  // namespace musa
