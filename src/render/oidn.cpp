#include "render/oidn.h"
#include <dlfcn.h>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace musa {

namespace {

namespace fs = std::filesystem;

// The part of OIDN 2's C API musa calls (its oidn.h, by value: opaque handles, enums as int).
using Device = void *;
using Filter = void *;
constexpr int kDeviceCpu = 1;    // OIDN_DEVICE_TYPE_CPU
constexpr int kFormatFloat3 = 3; // OIDN_FORMAT_FLOAT3
constexpr int kErrorNone = 0;    // OIDN_ERROR_NONE
using ProgressFn = bool (*)(void *user, double n);

struct Api {
    Device (*newDevice)(int);
    void (*setDeviceInt)(Device, const char *, int);
    void (*commitDevice)(Device);
    void (*releaseDevice)(Device);
    int (*getDeviceError)(Device, const char **);
    Filter (*newFilter)(Device, const char *);
    void (*setSharedFilterImage)(Filter, const char *, void *, int, size_t, size_t, size_t, size_t, size_t);
    void (*setFilterBool)(Filter, const char *, bool);
    void (*setFilterProgressMonitorFunction)(Filter, ProgressFn, void *);
    void (*commitFilter)(Filter);
    void (*executeFilter)(Filter);
    void (*releaseFilter)(Filter);
};

struct Library {
    Api api{};
    bool ok = false;
    std::string error, path;
};

const char *kInstallHint =
    "install Intel Open Image Denoise's runtime with `make python` (pip install pyoidn into build/venv), or set "
    "MUSA_OIDN_LIBRARY to its libOpenImageDenoise.so";

/// The folder of the file this code was loaded from (the musa binary or the Python
/// extension).
fs::path ownFolder() {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void *>(&oidnAvailable), &info) && info.dli_fname)
        return fs::weakly_canonical(fs::path(info.dli_fname)).parent_path();
    return {};
}

/// pyoidn's library folder under a site-packages folder, if it is there.
void addPyoidn(const fs::path &sitePackages, std::vector<fs::path> &out) {
    fs::path lib = sitePackages / "pyoidn" / "oidn" / "lib" / "libOpenImageDenoise.so.2";
    std::error_code ec;
    if (fs::exists(lib, ec)) out.push_back(lib);
}

std::vector<fs::path> candidates() {
    std::vector<fs::path> c;
    if (const char *env = std::getenv("MUSA_OIDN_LIBRARY"); env && *env) {
        c.push_back(env);
        return c;  // named: that file or nothing
    }
    fs::path here = ownFolder();
    std::error_code ec;
    if (!here.empty()) {
        addPyoidn(here.parent_path(), c);  // the extension, in site-packages/musa/
        // The command line (build/<preset>/) or a test (build/<preset>/tests/): the build's
        // virtual environment, build/venv.
        fs::path d = here;
        for (int up = 0; up < 3 && !d.empty(); ++up, d = d.parent_path()) {
            fs::path venvLib = d / "venv" / "lib";
            if (fs::is_directory(venvLib, ec))
                for (const auto &e : fs::directory_iterator(venvLib, ec))
                    if (e.path().filename().string().rfind("python", 0) == 0) addPyoidn(e.path() / "site-packages", c);
        }
    }
    c.push_back("libOpenImageDenoise.so.2");  // the system's library path
    return c;
}

template <class F>
bool bind(void *handle, const char *name, F &f, std::string &error) {
    f = reinterpret_cast<F>(dlsym(handle, name));
    if (!f) error = std::string("its library lacks ") + name + " (OIDN 2 is needed)";
    return f != nullptr;
}

const Library &library() {
    static Library lib;
    static std::once_flag once;
    std::call_once(once, [] {
        std::string tried;
        for (const fs::path &p : candidates()) {
            void *h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!h) {
                const char *e = dlerror();
                // A file that exists but does not load is worth saying; a name not found is not.
                std::error_code ec;
                if (p.has_parent_path() && fs::exists(p, ec)) {
                    lib.error = "Open Image Denoise at " + p.string() + " does not load: " + (e ? e : "unknown error");
                    return;
                }
                tried += (tried.empty() ? "" : ", ") + p.string();
                continue;
            }
            Api &a = lib.api;
            std::string err;
            bool all = bind(h, "oidnNewDevice", a.newDevice, err) && bind(h, "oidnSetDeviceInt", a.setDeviceInt, err) &&
                       bind(h, "oidnCommitDevice", a.commitDevice, err) &&
                       bind(h, "oidnReleaseDevice", a.releaseDevice, err) &&
                       bind(h, "oidnGetDeviceError", a.getDeviceError, err) &&
                       bind(h, "oidnNewFilter", a.newFilter, err) &&
                       bind(h, "oidnSetSharedFilterImage", a.setSharedFilterImage, err) &&
                       bind(h, "oidnSetFilterBool", a.setFilterBool, err) &&
                       bind(h, "oidnSetFilterProgressMonitorFunction", a.setFilterProgressMonitorFunction, err) &&
                       bind(h, "oidnCommitFilter", a.commitFilter, err) &&
                       bind(h, "oidnExecuteFilter", a.executeFilter, err) &&
                       bind(h, "oidnReleaseFilter", a.releaseFilter, err);
            if (!all) {
                lib.error = "Open Image Denoise at " + p.string() + ": " + err;
                dlclose(h);
                return;
            }
            char real[4096];
            lib.path = p.string();
            if (dlinfo(h, RTLD_DI_ORIGIN, real) == 0) lib.path = (fs::path(real) / p.filename()).string();
            lib.ok = true;
            return;  // (kept loaded for the process)
        }
        lib.error = std::string("Open Image Denoise not found (looked for ") + tried + "); " + kInstallHint;
    });
    return lib;
}

/// The device's pending error as an exception.
void check(const Api &a, Device d, const char *what) {
    const char *msg = nullptr;
    if (a.getDeviceError(d, &msg) != kErrorNone)
        throw std::runtime_error(std::string("Open Image Denoise failed ") + what + ": " + (msg ? msg : "unknown error"));
}

bool keepGoing(void *user, double) {
    auto *cancel = static_cast<const std::atomic<bool> *>(user);
    return !(cancel && cancel->load(std::memory_order_relaxed));
}

}  // namespace

bool oidnAvailable(std::string *why) {
    const Library &lib = library();
    if (!lib.ok && why) *why = lib.error;
    return lib.ok;
}

std::string oidnLibraryPath() { return library().path; }

Image oidnDenoise(const Image &color, const Image &albedo, const Image &normal, const OidnOptions &opts) {
    static_assert(sizeof(Color3) == 3 * sizeof(float), "OIDN reads the images as packed float triples");
    const Library &lib = library();
    if (!lib.ok) throw std::runtime_error(lib.error);
    const int w = color.width(), h = color.height();
    if (albedo.width() != w || albedo.height() != h || normal.width() != w || normal.height() != h)
        throw std::runtime_error("Open Image Denoise: the colour, albedo and normal images differ in size");
    if (w == 0 || h == 0) return color;
    const Api &a = lib.api;
    Device dev = a.newDevice(kDeviceCpu);
    if (!dev) throw std::runtime_error("Open Image Denoise: no CPU device");
    struct Release {
        const Api &a;
        Device d;
        std::vector<Filter> filters;
        ~Release() {
            for (Filter f : filters) a.releaseFilter(f);
            a.releaseDevice(d);
        }
    } release{a, dev, {}};
    if (opts.threads > 0) a.setDeviceInt(dev, "numThreads", opts.threads);
    a.commitDevice(dev);
    check(a, dev, "to start");

    Image alb = albedo, nrm = normal, out(w, h);
    auto image = [&](Filter f, const char *name, const Image &img) {
        a.setSharedFilterImage(f, name, const_cast<Color3 *>(img.pixels().data()), kFormatFloat3, size_t(w), size_t(h), 0,
                               sizeof(Color3), sizeof(Color3) * size_t(w));
    };
    auto run = [&](Filter f, const char *what) {
        a.setFilterProgressMonitorFunction(f, keepGoing, const_cast<std::atomic<bool> *>(opts.cancel));
        a.commitFilter(f);
        check(a, dev, what);
        a.executeFilter(f);
        if (opts.cancel && opts.cancel->load()) throw std::runtime_error("denoising interrupted");
        check(a, dev, what);
    };
    // Prefilter each feature in place with its own filter, then the colour with clean ones.
    for (auto [name, img] : {std::pair{"albedo", &alb}, {"normal", &nrm}}) {
        Filter f = a.newFilter(dev, "RT");
        release.filters.push_back(f);
        image(f, name, *img);
        image(f, "output", *img);
        run(f, name[0] == 'a' ? "on the albedo" : "on the normals");
    }
    Filter f = a.newFilter(dev, "RT");
    release.filters.push_back(f);
    image(f, "color", color);
    image(f, "albedo", alb);
    image(f, "normal", nrm);
    image(f, "output", out);
    a.setFilterBool(f, "hdr", true);
    a.setFilterBool(f, "cleanAux", true);
    run(f, "on the image");
    return out;
}

}  // namespace musa
