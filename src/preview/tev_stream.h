// Streams a render to a running tev or HDRView (`musa render --tev [HOST:PORT]`), over
// tev's TCP protocol, as pbrt-v4's --display-server does: it creates the image, then after
// each pass sends the tiles that changed (linear RGB floats). It runs on a thread of its
// own, reading the LiveRender: the render never waits for it. A viewer that is not there,
// or goes away, is retried once a second, silently; when it comes back the image is
// created again and sent whole.
//
// The protocol (tev's IPC): each packet is a little-endian uint32 of its whole length
// (these four bytes included), a type byte, and fields: strings NUL-terminated, bools one
// byte. CreateImage (4): grabFocus, name, int32 width, height, channel count, channel
// names. UpdateImageV3 (6): grabFocus, name, int32 channel count, names, int32 x, y,
// width, height, int64 offset and stride of each channel, then the floats.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>
#include "preview/live_render.h"

namespace musa {

namespace tev {
/// The bytes of the packets (exposed for tests).
std::string createImage(const std::string &name, int width, int height);
/// Tile [x, x+w) x [y, y+h) of `img`, channels R, G, B.
std::string updateImage(const std::string &name, const Image &img, int x, int y, int w, int h);
}  // namespace tev

class TevStream {
public:
    static constexpr int kDefaultPort = 14158;
    static constexpr int kTile = 128;

    TevStream(LiveRender &live, std::string host, int port, std::string imageName);
    /// Sends the last state of the image (if a viewer is there) and stops.
    ~TevStream();
    TevStream(const TevStream &) = delete;
    TevStream &operator=(const TevStream &) = delete;

    /// Packets sent so far (for tests and the summary).
    uint64_t packetsSent() const { return sent_.load(); }

private:
    void run();
    bool connect();
    bool send(const std::string &bytes);
    void disconnect();

    LiveRender &live_;
    std::string host_, name_;
    int port_;
    int socket_ = -1;
    std::atomic<bool> done_{false};
    std::atomic<uint64_t> sent_{0};
    Image shown_;  // what the viewer has, to send only tiles that changed
    std::thread thread_;
};

}  // namespace musa
