// The browser preview of a render (`musa render --preview`): a small HTTP server
// (cpp-httplib) that serves one self-contained page and the current render's data, nothing
// else: no files, no listing. Every request must carry the server's random token
// (`?token=`), else 403; an unknown path is 404. It binds a loopback address unless told to
// bind another (PreviewOptions::allowRemote), and a free port unless given one.
//
//   GET  /?token=T                     the page
//   GET  /status?token=T               JSON: scene, size, spp done and asked, pass, elapsed,
//                                      ETA, samples/s, rays/s, state, version
//   GET  /image?token=T&output=O&exposure=E
//                                      PNG of output O (color, variance, albedo, normal,
//                                      denoised), sRGB after 2^E
//   POST /stop?token=T                 stops the render as Ctrl-C does (its outputs are saved)
#pragma once
#include <atomic>
#include <memory>
#include <string>
#include "preview/live_render.h"

namespace musa {

struct PreviewOptions {
    std::string host = "127.0.0.1";
    int port = 0;              ///< 0: a free one
    bool allowRemote = false;  ///< bind a host that is not a loopback address
};

/// Splits "HOST:PORT", "HOST" or ":PORT" (port 0 to 65535); std::invalid_argument naming
/// `option` otherwise.
PreviewOptions parsePreviewAddress(const std::string &text, const std::string &option);
/// Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool isLoopback(const std::string &host);

class PreviewServer {
public:
    /// Binds and starts serving `live`; the stop button sets `*stop`. A one-line
    /// std::runtime_error if the address cannot be bound, or is not loopback and
    /// allowRemote is not set.
    PreviewServer(LiveRender &live, const PreviewOptions &opts, std::atomic<bool> *stop);
    ~PreviewServer();  ///< stops serving (requests in flight finish)
    PreviewServer(const PreviewServer &) = delete;
    PreviewServer &operator=(const PreviewServer &) = delete;

    int port() const { return port_; }
    const std::string &token() const { return token_; }
    /// http://HOST:PORT/?token=T
    std::string url() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::string host_, token_;
    int port_ = 0;
};

}  // namespace musa
