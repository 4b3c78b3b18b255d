#include "preview/tev_stream.h"
#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cstring>

namespace musa {

namespace tev {
namespace {
struct Writer {
    std::string bytes = std::string(4, '\0');  // the length, set last
    template <class T>
    void pod(T v) {
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));  // (little-endian machines only, as tev itself)
        bytes.append(b, sizeof(T));
    }
    void str(const std::string &s) {
        bytes += s;
        bytes += '\0';
    }
    std::string done() {
        uint32_t n = uint32_t(bytes.size());
        std::memcpy(bytes.data(), &n, 4);
        return std::move(bytes);
    }
};
}  // namespace

std::string createImage(const std::string &name, int width, int height) {
    Writer w;
    w.pod<uint8_t>(4);
    w.pod<uint8_t>(0);  // grabFocus
    w.str(name);
    w.pod<int32_t>(width);
    w.pod<int32_t>(height);
    w.pod<int32_t>(3);
    for (const char *c : {"R", "G", "B"}) w.str(c);
    return w.done();
}

std::string updateImage(const std::string &name, const Image &img, int x, int y, int tw, int th) {
    Writer w;
    w.pod<uint8_t>(6);
    w.pod<uint8_t>(0);
    w.str(name);
    w.pod<int32_t>(3);
    for (const char *c : {"R", "G", "B"}) w.str(c);
    for (int v : {x, y, tw, th}) w.pod<int32_t>(v);
    for (int64_t c = 0; c < 3; ++c) w.pod<int64_t>(c);  // offsets: interleaved RGB
    for (int c = 0; c < 3; ++c) w.pod<int64_t>(3);      // strides
    for (int j = y; j < y + th; ++j)
        for (int i = x; i < x + tw; ++i) {
            const Color3 &p = img.at(i, j);
            for (int c = 0; c < 3; ++c) w.pod<float>(p[c]);
        }
    return w.done();
}
}  // namespace tev

TevStream::TevStream(LiveRender &live, std::string host, int port, std::string imageName)
    : live_(live), host_(std::move(host)), name_(std::move(imageName)), port_(port) {
    thread_ = std::thread([this] { run(); });
}

TevStream::~TevStream() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
    disconnect();
}

bool TevStream::connect() {
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    if (getaddrinfo(host_.c_str(), std::to_string(port_).c_str(), &hints, &res) != 0) return false;
    for (addrinfo *a = res; a; a = a->ai_next) {
        int s = ::socket(a->ai_family, a->ai_socktype, a->ai_protocol);
        if (s < 0) continue;
        timeval timeout{2, 0};  // a viewer that stops reading must not hold the stream forever
        setsockopt(s, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
        if (::connect(s, a->ai_addr, a->ai_addrlen) == 0) {
            socket_ = s;
            break;
        }
        ::close(s);
    }
    freeaddrinfo(res);
    return socket_ >= 0;
}

bool TevStream::send(const std::string &bytes) {
    size_t off = 0;
    while (off < bytes.size()) {
        ssize_t n = ::send(socket_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
        if (n <= 0) {
            disconnect();
            return false;
        }
        off += size_t(n);
    }
    ++sent_;
    return true;
}

void TevStream::disconnect() {
    if (socket_ >= 0) ::close(socket_);
    socket_ = -1;
    shown_ = Image();
}

void TevStream::run() {
    uint64_t version = 0, sentVersion = 0;
    for (;;) {
        const bool last = done_.load();
        LiveStatus s = last ? live_.status() : live_.waitPast(version, 0.25);
        version = s.version;
        if (s.sppDone > 0 && (sentVersion != version || shown_.empty())) {
            if (socket_ < 0 && connect()) sentVersion = 0;  // (re)connected: create and send it whole
            if (socket_ >= 0) {
                Image img = live_.image(LiveRender::Output::Color);
                bool ok = true;
                if (shown_.empty() || shown_.width() != img.width() || shown_.height() != img.height()) {
                    ok = send(tev::createImage(name_, img.width(), img.height()));
                    shown_ = Image();
                }
                for (int y = 0; ok && y < img.height(); y += kTile)
                    for (int x = 0; ok && x < img.width(); x += kTile) {
                        int w = std::min(kTile, img.width() - x), h = std::min(kTile, img.height() - y);
                        bool changed = shown_.empty();
                        for (int j = y; !changed && j < y + h; ++j)
                            changed = std::memcmp(&img.at(x, j), &shown_.at(x, j), sizeof(Color3) * size_t(w)) != 0;
                        if (changed) ok = send(tev::updateImage(name_, img, x, y, w, h));
                    }
                if (ok) {
                    shown_ = std::move(img);
                    sentVersion = version;
                }
            }
        }
        if (last) return;
        if (socket_ < 0) {  // no viewer: look again in a second (or at the end)
            for (int i = 0; i < 10 && !done_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
    }
}

}  // namespace musa
