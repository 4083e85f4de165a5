// src/explore/server.cpp: the server's life (bind, run, stop), its guard and the page.
#include "src/explore/server.h"

#include <fmt/format.h>
#include <qjulia/error.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "src/explore/guard.h"
#include "src/explore/page.h"
#include "src/explore/server_state.h"
#include "src/scene/scene_loader.h"

namespace qjulia::explore {

namespace {

// A slow client holds a pool thread for at most these; a browser keeps its connection alive a
// while between frames.
constexpr int kReadTimeoutSeconds = 10;
constexpr int kWriteTimeoutSeconds = 10;
constexpr int kKeepAliveSeconds = 5;
// Enough threads that a tab's six connections and a few stalled clients leave room for others.
constexpr std::size_t kThreads = 32;

std::string cookieName(int port) { return fmt::format("qjulia_explore_{}", port); }

// Refuses requests from anywhere but the page of this server, and without the token. The page's
// own files (its modules) may also show the token by the cookie the page sets, since a browser
// fetches them without our headers. True when it refused the request (and answered it).
bool refuse(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    const std::string refusal = hostOrOriginRefusal(
        s.hosts, request.header("Host"), request.header("Origin"), request.hasHeader("Origin"));
    if (!refusal.empty()) {
        replyError(response, 403, "forbidden", refusal);
        return true;
    }
    std::string token = request.param("token");
    if (token.empty()) token = bearerToken(request.header("Authorization"));
    if (token.empty() && request.path().rfind("/page/", 0) == 0)
        token = cookieValue(request.header("Cookie"), cookieName(s.port));
    if (!sameToken(token, s.token)) {
        replyError(response, 403, "forbidden",
                   token.empty() ? "this server needs its token: open the URL it printed"
                                 : "wrong token: open the URL the server printed");
        return true;
    }
    return false;
}

void servePageFile(Server::State& s, const std::string& name, HttpResponse& response) {
    const std::string_view content = pageFile(name);
    if (content.data() == nullptr) {
        replyError(response, 404, "not found", "no page file " + name);
        return;
    }
    response.setHeader("Content-Security-Policy",
                       "default-src 'self'; img-src 'self' blob: data:; script-src 'self'; "
                       "style-src 'self'; connect-src 'self'; frame-ancestors 'none'; "
                       "base-uri 'none'; form-action 'none'");
    if (name == "index.html")  // the modules' fetches show the token by this cookie
        response.setHeader("Set-Cookie", fmt::format("{}={}; Path=/page/; HttpOnly; "
                                                     "SameSite=Strict",
                                                     cookieName(s.port), s.token));
    response.setContent(std::string(content), pageContentType(name));
}

}  // namespace

void replyError(HttpResponse& response, int status, const std::string& kind,
                const std::string& message, const std::string& key) {
    nlohmann::json body{{"error", kind}, {"message", message}};
    if (!key.empty()) body["key"] = key;
    response.setStatus(status);
    response.setContent(body.dump(), "application/json");
}

namespace {

// The server's routes and guard, on a server of the HTTP module.
void serveOn(Server::State& s, const HttpModule& module) {
    HttpSettings settings;
    settings.threads = kThreads;
    settings.maxBodyBytes = kMaxBodyBytes;
    settings.readTimeoutSeconds = kReadTimeoutSeconds;
    settings.writeTimeoutSeconds = kWriteTimeoutSeconds;
    settings.keepAliveSeconds = kKeepAliveSeconds;
    settings.defaultHeaders = {{"Cache-Control", "no-store"},
                               {"X-Content-Type-Options", "nosniff"},
                               {"Referrer-Policy", "no-referrer"},
                               {"X-Frame-Options", "DENY"}};
    s.http = module.createServer(settings);
    if (!s.http) throw IoError("the HTTP server module could not create a server");
    HttpServer& http = *s.http;
    // The handlers catch what they throw: nothing may escape into the module (http.h).
    http.guard([&s](const HttpRequest& request, HttpResponse& response) {
        try {
            return refuse(s, request, response);
        } catch (...) {
            replyError(response, 500, "internal", "the request could not be checked");
            return true;
        }
    });
    http.get("/", [&s](const HttpRequest&, HttpResponse& response) {
        try {
            servePageFile(s, "index.html", response);
        } catch (...) {
            replyError(response, 500, "internal", "the page could not be served");
        }
    });
    http.get(R"(/page/([a-z_]+\.(js|css)))",
             [&s](const HttpRequest& request, HttpResponse& response) {
                 try {
                     servePageFile(s, request.match(1), response);
                 } catch (...) {
                     replyError(response, 500, "internal", "the page could not be served");
                 }
             });
    addApiRoutes(s);
}

}  // namespace

Server::Server(ServerOptions options) : state_(std::make_unique<State>()) {
    State& s = *state_;
    s.options = std::move(options);
    s.token = s.options.token.empty() ? randomToken() : s.options.token;
    std::error_code error;
    if (!std::filesystem::is_directory(s.options.saveDir, error))
        throw UsageError(fmt::format("--save-dir {}: not a directory", s.options.saveDir));
    if (s.options.scenePath.empty()) {
        s.sceneName = "default.toml";
        s.sceneFolder = std::filesystem::current_path().string();
        s.sceneText = scene::parseScene(std::string(defaultSceneText()), s.sceneName).renderedText;
    } else {
        s.sceneName = s.options.scenePath;
        const std::filesystem::path folder =
            std::filesystem::absolute(s.options.scenePath).parent_path();
        s.sceneFolder = folder.lexically_normal().string();
        const Scene opened = scene::loadScene(s.options.scenePath);
        checkLimits(opened, s.options.limits);
        s.sceneText = opened.renderedText;
    }
}

Server::~Server() { stop(); }

int Server::bind() {
    State& s = *state_;
    if (!s.http) serveOn(s, httpModule());
    const int port = s.http->bind(s.options.bind, s.options.port);
    if (port <= 0)
        throw IoError(
            fmt::format("cannot listen on {}:{}: the address is in use or not this "
                        "machine's; give another --port or --bind",
                        s.options.bind, s.options.port));
    s.port = port;
    s.hosts = allowedHosts(s.options.bind, port, s.options.allowHosts);
    return port;
}

std::string Server::url() const {
    const State& s = *state_;
    const bool wildcard = s.options.bind == "0.0.0.0" || s.options.bind == "::";
    std::string host = wildcard ? "127.0.0.1" : s.options.bind;
    if (host.find(':') != std::string::npos) host = "[" + host + "]";
    return fmt::format("http://{}:{}/?token={}", host, s.port, s.token);
}

void Server::run() {
    if (state_->http) state_->http->listen();
}

void Server::stop() {
    state_->renders.cancelAll();
    state_->stills.cancelAll();
    if (state_->http) state_->http->stop();
}

}  // namespace qjulia::explore
