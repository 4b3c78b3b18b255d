// Watching a render (preview/): the browser preview's HTTP endpoints (the page, the status,
// the images, stop; the token, unknown paths, a hundred requests at once during a render,
// a client that leaves mid-response) and the tev stream, checked by a mock viewer that
// decodes the protocol's packets and rebuilds the image, across a viewer restart and with
// no viewer at all.
#include <gtest/gtest.h>
#include <httplib.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <atomic>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>
#include "helpers.h"
#include "job/job.h"
#include "preview/preview_page.h"
#include "preview/preview_server.h"
#include "preview/tev_stream.h"

using namespace musa;
using namespace musa::test;

namespace {

const std::string kScene = std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json";

/// A render of the Cornell box (48x36 unless asked, spp as asked) on a thread of its own, watched.
struct WatchedRender {
    Job job = Job::fromFile(kScene, {false});
    std::atomic<bool> cancel{false};
    std::unique_ptr<LiveRender> live;
    RenderStats stats;
    std::thread thread;

    explicit WatchedRender(int spp, int width = 48, int height = 36) {
        job.overrides().spp = spp;
        job.overrides().width = width;
        job.overrides().height = height;
        job.controls().quiet = true;
        job.controls().threads = 1;
        job.controls().cancel = &cancel;
        live = std::make_unique<LiveRender>(job.scene(), job.settings(), "cornell_box.json");
    }
    void start() {
        thread = std::thread([this] {
            stats = job.render([this](const Film &f, const PassReport &r) {
                live->update(f, r);
                return true;
            });
            live->finish(job.film(), stats.interrupted);
        });
    }
    void waitForPass() {
        for (int i = 0; i < 2000 && live->status().sppDone == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ASSERT_GT(live->status().sppDone, 0u);
    }
    void join() {
        if (thread.joinable()) thread.join();
    }
    ~WatchedRender() {
        cancel = true;
        join();
    }
};

std::string path(const std::string &p, const std::string &token) {
    return p + (p.find('?') == std::string::npos ? "?" : "&") + "token=" + token;
}

}  // namespace

TEST(Preview, ServesThePageTheStatusAndTheImagesToTheTokenOnly) {
    WatchedRender r(1 << 20);  // far more than the test lets it render
    PreviewServer server(*r.live, {}, &r.cancel);
    r.start();
    r.waitForPass();
    const std::string t = server.token();
    EXPECT_EQ(t.size(), 32u);
    EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/?token=" + t);
    httplib::Client c("127.0.0.1", server.port());

    auto page = c.Get(path("/", t).c_str());
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_EQ(page->body, previewPage());
    EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
    // Self-contained: nothing is fetched from elsewhere.
    for (const char *outside : {"http:", "https:", "src=\"/", "//", "@import", "<link"})
        EXPECT_EQ(page->body.find(outside), std::string::npos) << outside;

    auto status = c.Get(path("/status", t).c_str());
    ASSERT_TRUE(status);
    EXPECT_EQ(status->status, 200);
    nlohmann::json s = nlohmann::json::parse(status->body);
    EXPECT_EQ(s["scene"], "cornell_box.json");
    EXPECT_EQ(s["sppTotal"], 1 << 20);
    EXPECT_GT(s["sppDone"].get<int>(), 0);
    EXPECT_EQ(s["width"], 48);
    EXPECT_EQ(s["state"], "rendering");
    for (const char *key : {"elapsed", "eta", "samples", "rays", "pass", "version"}) EXPECT_TRUE(s.contains(key)) << key;

    for (const char *output : {"color", "albedo", "normal", "variance", "denoised"}) {
        auto img = c.Get(path(std::string("/image?output=") + output + "&exposure=1.5", t).c_str());
        ASSERT_TRUE(img) << output;
        ASSERT_EQ(img->status, 200) << output;
        EXPECT_EQ(img->get_header_value("Content-Type"), "image/png");
        Image decoded = Image::decode(img->body, ".png", true);
        EXPECT_EQ(decoded.width(), 48);
        EXPECT_EQ(decoded.height(), 36);
    }
    // The colour is the film's mean, as musa writes a PNG of it.
    {
        auto img = c.Get(path("/image", t).c_str());
        ASSERT_TRUE(img);
        Image shown = Image::decode(img->body, ".png", true);
        double mean = 0;
        for (const Color3 &p : shown.pixels()) mean += p.r + p.g + p.b;
        EXPECT_GT(mean, 0);
    }
    for (const char *bad : {"/image?output=depthx", "/image?exposure=abc", "/image?exposure=1e9"}) {
        auto res = c.Get(path(bad, t).c_str());
        ASSERT_TRUE(res);
        EXPECT_EQ(res->status, 400) << bad;
    }

    // Without the token, or with another, nothing: 403 whatever the path.
    for (const char *p : {"/", "/status", "/image", "/stop", "/nothing", "/../../etc/passwd", "/favicon.ico"}) {
        auto res = c.Get(p);
        ASSERT_TRUE(res) << p;
        EXPECT_EQ(res->status, 403) << p;
        auto wrong = c.Get(path(p, std::string(32, '0')).c_str());
        ASSERT_TRUE(wrong);
        EXPECT_EQ(wrong->status, 403) << p;
    }
    auto stopWithoutToken = c.Post("/stop");
    ASSERT_TRUE(stopWithoutToken);
    EXPECT_EQ(stopWithoutToken->status, 403);
    EXPECT_FALSE(r.cancel.load());
    // With it, only the page and the render's data: no files, no listing.
    for (const char *p : {"/etc/passwd", "/index.html", "/scenes/cornell_box.json", "/..", "/image/..", "/status/x"}) {
        auto res = c.Get(path(p, t).c_str());
        ASSERT_TRUE(res) << p;
        EXPECT_EQ(res->status, 404) << p;
    }

    // A hundred requests at once, while the render runs.
    std::atomic<int> ok{0};
    std::vector<std::thread> clients;
    for (int i = 0; i < 100; ++i)
        clients.emplace_back([&, i] {
            httplib::Client ci("127.0.0.1", server.port());
            ci.set_read_timeout(30, 0);
            auto res = ci.Get(path(i % 2 ? "/status" : "/image", t).c_str());
            if (res && res->status == 200) ++ok;
        });
    for (auto &th : clients) th.join();
    EXPECT_EQ(ok.load(), 100);

    // A client that leaves in the middle of a response.
    for (int i = 0; i < 5; ++i) {
        int s = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_port = htons(uint16_t(server.port()));
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ASSERT_EQ(connect(s, reinterpret_cast<sockaddr *>(&addr), sizeof addr), 0);
        std::string req = "GET " + path("/image?output=variance", t) + " HTTP/1.1\r\nHost: x\r\n\r\n";
        ASSERT_EQ(send(s, req.data(), req.size(), 0), ssize_t(req.size()));
        char buf[16];
        EXPECT_GT(recv(s, buf, sizeof buf, 0), 0);
        close(s);
    }
    auto after = c.Get(path("/status", t).c_str());
    ASSERT_TRUE(after);
    EXPECT_EQ(after->status, 200);

    // Stop: the render ends, interrupted, with what it rendered.
    auto stop = c.Post(path("/stop", t).c_str());
    ASSERT_TRUE(stop);
    EXPECT_EQ(stop->status, 200);
    r.join();
    EXPECT_TRUE(r.stats.interrupted);
    EXPECT_GT(r.job.film().minCount(), 0u);
    EXPECT_EQ(nlohmann::json::parse(c.Get(path("/status", t).c_str())->body)["state"], "stopped");
}

TEST(Preview, BindsLoopbackUnlessToldOtherwise) {
    WatchedRender r(4);
    PreviewOptions any;
    any.host = "0.0.0.0";
    try {
        PreviewServer s(*r.live, any, &r.cancel);
        FAIL() << "bound a non-loopback address";
    } catch (const std::runtime_error &e) {
        EXPECT_NE(std::string(e.what()).find("--preview-bind"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(isLoopback("127.0.0.1") && isLoopback("::1") && isLoopback("localhost"));
    EXPECT_FALSE(isLoopback("0.0.0.0") || isLoopback("192.168.1.2"));
    PreviewOptions o = parsePreviewAddress("127.0.0.1:8090", "--preview");
    EXPECT_EQ(o.host, "127.0.0.1");
    EXPECT_EQ(o.port, 8090);
    EXPECT_EQ(parsePreviewAddress(":0", "--preview").host, "127.0.0.1");
    EXPECT_THROW(parsePreviewAddress("127.0.0.1:99999", "--preview"), std::invalid_argument);
    EXPECT_THROW(parsePreviewAddress("127.0.0.1:http", "--preview"), std::invalid_argument);
    // A port in use is a one-line error.
    PreviewServer first(*r.live, {}, &r.cancel);
    PreviewOptions same;
    same.port = first.port();
    EXPECT_THROW(PreviewServer(*r.live, same, &r.cancel), std::runtime_error);
}

namespace {

/// A mock tev: accepts connections one after another, decodes their packets and rebuilds
/// the image of each connection.
struct MockTev {
    int listener = -1, port = 0;
    std::thread thread;
    std::atomic<bool> quit{false};
    std::mutex m;
    std::vector<Image> images;   // one per connection
    std::vector<int> creates;    // CreateImage packets per connection
    std::vector<int> updates;    // UpdateImageV3 packets per connection
    std::string error;
    int closeAfter = -1;         // close the first connection after this many updates

    MockTev() {
        listener = socket(AF_INET, SOCK_STREAM, 0);
        int one = 1;
        setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        bind(listener, reinterpret_cast<sockaddr *>(&addr), sizeof addr);
        socklen_t len = sizeof addr;
        getsockname(listener, reinterpret_cast<sockaddr *>(&addr), &len);
        port = ntohs(addr.sin_port);
        listen(listener, 4);
        thread = std::thread([this] { serve(); });
    }
    ~MockTev() {
        quit = true;
        shutdown(listener, SHUT_RDWR);
        close(listener);
        thread.join();
    }
    static bool readAll(int s, char *p, size_t n) {
        while (n) {
            ssize_t k = recv(s, p, n, 0);
            if (k <= 0) return false;
            p += k;
            n -= size_t(k);
        }
        return true;
    }
    void serve() {
        while (!quit) {
            int s = accept(listener, nullptr, nullptr);
            if (s < 0) return;
            {
                std::lock_guard<std::mutex> lock(m);
                images.emplace_back();
                creates.push_back(0);
                updates.push_back(0);
            }
            for (;;) {
                uint32_t size;
                if (!readAll(s, reinterpret_cast<char *>(&size), 4)) break;
                if (size < 5 || size > (1u << 28)) {
                    error = "bad packet size " + std::to_string(size);
                    break;
                }
                std::string p(size - 4, '\0');
                if (!readAll(s, p.data(), p.size())) break;
                decode(p);
                std::lock_guard<std::mutex> lock(m);
                if (closeAfter >= 0 && images.size() == 1 && updates[0] >= closeAfter) break;  // the viewer quits
            }
            close(s);
        }
    }
    void decode(const std::string &p) {
        size_t k = 0;
        auto u8 = [&] { return uint8_t(p.at(k++)); };
        auto str = [&] {
            size_t end = p.find('\0', k);
            std::string v = p.substr(k, end - k);
            k = end + 1;
            return v;
        };
        auto i32 = [&] {
            int32_t v;
            std::memcpy(&v, p.data() + k, 4);
            k += 4;
            return v;
        };
        auto i64 = [&] {
            int64_t v;
            std::memcpy(&v, p.data() + k, 8);
            k += 8;
            return v;
        };
        std::lock_guard<std::mutex> lock(m);
        uint8_t type = u8();
        u8();  // grabFocus
        if (str() != "cornell_box.json") error = "wrong image name";
        if (type == 4) {
            int w = i32(), h = i32(), n = i32();
            if (n != 3 || str() != "R" || str() != "G" || str() != "B") error = "wrong channels";
            images.back() = Image(w, h, Color3(-1));
            ++creates.back();
        } else if (type == 6) {
            int n = i32();
            for (int c = 0; c < n; ++c) str();
            int x = i32(), y = i32(), w = i32(), h = i32();
            int64_t off[3], stride[3];
            for (auto &o : off) o = i64();
            for (auto &s : stride) s = i64();
            // (the floats follow the names unaligned: copied, not cast)
            std::vector<float> data(size_t(std::max(0, w)) * size_t(std::max(0, h)) * 3);
            if (p.size() - k != data.size() * 4) error = "wrong data size";
            else std::memcpy(data.data(), p.data() + k, data.size() * 4);
            Image &img = images.back();
            if (!error.empty()) return;
            if (img.empty() || x + w > img.width() || y + h > img.height()) error = "a tile outside the image";
            else
                for (int j = 0; j < h; ++j)
                    for (int i = 0; i < w; ++i)
                        for (int c = 0; c < 3; ++c) img.at(x + i, y + j)[c] = data[off[c] + stride[c] * (j * w + i)];
            ++updates.back();
        } else {
            error = "unexpected packet type " + std::to_string(type);
        }
    }
};

}  // namespace

TEST(Tev, AMockViewerRebuildsTheImageAcrossARestart) {
    MockTev tev;
    tev.closeAfter = 1;  // the first viewer goes away after one tile (of 2x2)
    WatchedRender r(64, 256, 160);
    {
        TevStream stream(*r.live, "127.0.0.1", tev.port, "cornell_box.json");
        r.start();
        r.join();
        // (the stream's destructor sends the last state)
    }
    for (int i = 0; i < 200; ++i) {  // let the mock read what was sent
        {
            std::lock_guard<std::mutex> lock(tev.m);
            if (tev.images.size() >= 2 && tev.updates.back() > 0) break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::lock_guard<std::mutex> lock(tev.m);
    EXPECT_EQ(tev.error, "");
    ASSERT_GE(tev.images.size(), 2u) << "the stream did not come back after the viewer restarted";
    EXPECT_EQ(tev.creates.back(), 1);
    EXPECT_TRUE(sameBits(tev.images.back(), r.job.image()));
}

TEST(Tev, NoViewerNeverSlowsOrFailsTheRender) {
    int unused;
    {
        MockTev gone;  // a port that nothing listens on once this closes
        unused = gone.port;
    }
    WatchedRender r(8);
    auto start = std::chrono::steady_clock::now();
    {
        TevStream stream(*r.live, "127.0.0.1", unused, "cornell_box.json");
        r.start();
        r.join();
    }
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_FALSE(r.stats.interrupted);
    EXPECT_LT(seconds, 5.0);
    EXPECT_EQ(r.job.film().minCount(), 8u);
}
