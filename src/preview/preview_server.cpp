#include "preview/preview_server.h"
#include <httplib.h>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <nlohmann/json.hpp>
#include "preview/preview_page.h"

namespace musa {

PreviewOptions parsePreviewAddress(const std::string &text, const std::string &option) {
    PreviewOptions o;
    std::string host = text, port;
    if (size_t colon = text.rfind(':'); colon != std::string::npos && text.find(']') == std::string::npos) {
        host = text.substr(0, colon);
        port = text.substr(colon + 1);
    }
    if (!host.empty()) o.host = host;
    if (!port.empty()) {
        bool digits = port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos;
        long p = digits ? std::stol(port) : -1;
        if (p < 0 || p > 65535)
            throw std::invalid_argument(option + ": expected HOST:PORT with a port of 0 to 65535, got \"" + text + "\"");
        o.port = int(p);
    }
    return o;
}

bool isLoopback(const std::string &host) {
    return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

namespace {

std::string randomToken() {
    std::random_device device;  // the kernel's random source
    char buf[33];
    for (int i = 0; i < 4; ++i) std::snprintf(buf + 8 * i, 9, "%08x", unsigned(device()));
    return std::string(buf, 32);
}

/// Compares without stopping at the first difference.
bool sameToken(const std::string &a, const std::string &b) {
    if (a.size() != b.size()) return false;
    unsigned char diff = 0;
    for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
    return diff == 0;
}

void common(httplib::Response &res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Referrer-Policy", "no-referrer");
}

}  // namespace

struct PreviewServer::Impl {
    httplib::Server server;
    std::thread thread;
    // The last PNG sent, by version, output and exposure: watchers asking for the same
    // image (several tabs, a reload) share one encoding.
    std::mutex pngMutex;
    std::string pngKey, png;
};

PreviewServer::PreviewServer(LiveRender &live, const PreviewOptions &opts, std::atomic<bool> *stop)
    : impl_(std::make_unique<Impl>()), host_(opts.host), token_(randomToken()) {
    if (!isLoopback(opts.host) && !opts.allowRemote)
        throw std::runtime_error("--preview: " + opts.host +
                                 " is not a loopback address; --preview-bind " + opts.host + " serves other machines");
    httplib::Server &svr = impl_->server;
    // SO_REUSEADDR (a port in TIME_WAIT can be bound again) but not httplib's default
    // SO_REUSEPORT, with which another process could listen on the same port beside it.
    svr.set_socket_options([](socket_t sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    });
    svr.set_read_timeout(5, 0);
    svr.set_write_timeout(5, 0);
    svr.set_keep_alive_max_count(100);
    svr.set_pre_routing_handler([this](const httplib::Request &req, httplib::Response &res) {
        common(res);
        if (!req.has_param("token") || !sameToken(req.get_param_value("token"), token_)) {
            res.status = 403;
            res.set_content("403: this preview needs its token (the address musa printed)\n", "text/plain");
            return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
    });
    svr.Get("/", [](const httplib::Request &, httplib::Response &res) {
        res.set_header("Content-Security-Policy",
                       "default-src 'none'; img-src 'self'; connect-src 'self'; script-src 'unsafe-inline'; "
                       "style-src 'unsafe-inline'");
        res.set_content(previewPage(), "text/html; charset=utf-8");
    });
    svr.Get("/status", [&live](const httplib::Request &, httplib::Response &res) {
        LiveStatus s = live.status();
        nlohmann::json j = {{"scene", s.scene},     {"width", s.width},        {"height", s.height},
                            {"sppDone", s.sppDone}, {"sppTotal", s.sppTotal},  {"pass", s.pass},
                            {"elapsed", s.elapsed}, {"eta", s.etaSeconds()},   {"samples", s.samples},
                            {"rays", s.rays},       {"state", s.stateName()}, {"version", s.version}};
        res.set_content(j.dump(), "application/json");
    });
    svr.Get("/image", [&live, impl = impl_.get()](const httplib::Request &req, httplib::Response &res) {
        LiveRender::Output what = LiveRender::Output::Color;
        if (req.has_param("output") && !LiveRender::parseOutput(req.get_param_value("output"), what)) {
            res.status = 400;
            res.set_content("400: output is one of color, variance, albedo, normal, denoised\n", "text/plain");
            return;
        }
        float exposure = 0;
        if (req.has_param("exposure")) {
            const std::string e = req.get_param_value("exposure");
            char *end = nullptr;
            exposure = std::strtof(e.c_str(), &end);
            if (e.empty() || end != e.c_str() + e.size() || !std::isfinite(exposure) || std::abs(exposure) > 30) {
                res.status = 400;
                res.set_content("400: exposure is a number of stops, -30 to 30\n", "text/plain");
                return;
            }
        }
        const std::string key = std::to_string(live.status().version) + " " + std::to_string(int(what)) + " " +
                                std::to_string(exposure);
        std::lock_guard<std::mutex> lock(impl->pngMutex);
        if (key != impl->pngKey) {
            Image img = live.image(what);
            if (img.empty()) {
                res.status = 503;
                res.set_header("Retry-After", "1");
                res.set_content("503: no pass has finished yet\n", "text/plain");
                return;
            }
            impl->png = img.encodePng(exposure);
            impl->pngKey = key;
        }
        res.set_content(impl->png, "image/png");
    });
    svr.Post("/stop", [stop, &live](const httplib::Request &, httplib::Response &res) {
        if (stop) stop->store(true);
        res.set_content(nlohmann::json({{"stopping", true}, {"state", live.status().stateName()}}).dump(),
                        "application/json");
    });
    svr.set_error_handler([](const httplib::Request &, httplib::Response &res) {
        if (res.status == 404) res.set_content("404: not part of this preview\n", "text/plain");
    });
    port_ = opts.port == 0 ? svr.bind_to_any_port(opts.host) : (svr.bind_to_port(opts.host, opts.port) ? opts.port : -1);
    if (port_ <= 0)
        throw std::runtime_error("--preview: cannot listen on " + opts.host + ":" + std::to_string(opts.port) +
                                 " (in use, or not an address of this machine)");
    impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
    // Serving before the constructor returns, so that stop() in the destructor is seen.
    for (int i = 0; i < 5000 && !svr.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

PreviewServer::~PreviewServer() {
    impl_->server.stop();
    if (impl_->thread.joinable()) impl_->thread.join();
}

std::string PreviewServer::url() const {
    std::string host = host_.find(':') != std::string::npos ? "[" + host_ + "]" : host_;
    return "http://" + host + ":" + std::to_string(port_) + "/?token=" + token_;
}

}  // namespace musa
