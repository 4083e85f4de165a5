// src/explore/server.cpp: the server's life (bind, run, stop), its guard and the page.
#include "src/explore/server.h"

#include <fmt/format.h>
#include <qjulia/error.h>
#include <sys/socket.h>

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
// fetches them without our headers.
httplib::Server::HandlerResponse guard(Server::State& s, const httplib::Request& request,
                                       httplib::Response& response) {
    const std::string refusal =
        hostOrOriginRefusal(s.hosts, request.get_header_value("Host"),
                            request.get_header_value("Origin"), request.has_header("Origin"));
    if (!refusal.empty()) {
        replyError(response, 403, "forbidden", refusal);
        return httplib::Server::HandlerResponse::Handled;
    }
    std::string token = request.get_param_value("token");
    if (token.empty()) token = bearerToken(request.get_header_value("Authorization"));
    if (token.empty() && request.path.rfind("/page/", 0) == 0)
        token = cookieValue(request.get_header_value("Cookie"), cookieName(s.port));
    if (!sameToken(token, s.token)) {
        replyError(response, 403, "forbidden",
                   token.empty() ? "this server needs its token: open the URL it printed"
                                 : "wrong token: open the URL the server printed");
        return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
}

void servePageFile(Server::State& s, const std::string& name, httplib::Response& response) {
    const std::string_view content = pageFile(name);
    if (content.data() == nullptr) {
        replyError(response, 404, "not found", "no page file " + name);
        return;
    }
    response.set_header("Content-Security-Policy",
                        "default-src 'self'; img-src 'self' blob: data:; script-src 'self'; "
                        "style-src 'self'; connect-src 'self'; frame-ancestors 'none'; "
                        "base-uri 'none'; form-action 'none'");
    if (name == "index.html")  // the modules' fetches show the token by this cookie
        response.set_header("Set-Cookie", fmt::format("{}={}; Path=/page/; HttpOnly; "
                                                      "SameSite=Strict",
                                                      cookieName(s.port), s.token));
    response.set_content(std::string(content), pageContentType(name).c_str());
}

}  // namespace

void replyError(httplib::Response& response, int status, const std::string& kind,
                const std::string& message, const std::string& key) {
    nlohmann::json body{{"error", kind}, {"message", message}};
    if (!key.empty()) body["key"] = key;
    response.status = status;
    response.set_content(body.dump(), "application/json");
}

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

    httplib::Server& http = s.http;
    http.new_task_queue = [] { return new httplib::ThreadPool(kThreads); };
    // SO_REUSEADDR alone: cpp-httplib's default adds SO_REUSEPORT, which lets a second server
    // share a port in use, taking half of its connections, instead of failing to start.
    http.set_socket_options([](socket_t socket) {
        int yes = 1;
        ::setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    });
    http.set_payload_max_length(kMaxBodyBytes);
    http.set_read_timeout(kReadTimeoutSeconds, 0);
    http.set_write_timeout(kWriteTimeoutSeconds, 0);
    http.set_keep_alive_timeout(kKeepAliveSeconds);
    http.set_default_headers({{"Cache-Control", "no-store"},
                              {"X-Content-Type-Options", "nosniff"},
                              {"Referrer-Policy", "no-referrer"},
                              {"X-Frame-Options", "DENY"}});
    http.set_pre_routing_handler(
        [&s](const httplib::Request& request, httplib::Response& response) {
            return guard(s, request, response);
        });
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& response, std::exception_ptr error) {
            std::string what = "internal error";
            try {
                std::rethrow_exception(error);
            } catch (const std::exception& e) {
                what = e.what();
            } catch (...) {
            }
            replyError(response, 500, "internal", what);
        });
    http.Get("/", [&s](const httplib::Request&, httplib::Response& response) {
        servePageFile(s, "index.html", response);
    });
    http.Get(R"(/page/([a-z_]+\.(js|css)))",
             [&s](const httplib::Request& request, httplib::Response& response) {
                 servePageFile(s, request.matches[1], response);
             });
    addApiRoutes(s);
}

Server::~Server() { stop(); }

int Server::bind() {
    State& s = *state_;
    const int port =
        s.options.port == 0
            ? s.http.bind_to_any_port(s.options.bind)
            : (s.http.bind_to_port(s.options.bind, s.options.port) ? s.options.port : -1);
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

void Server::run() { state_->http.listen_after_bind(); }

void Server::stop() {
    state_->renders.cancelAll();
    state_->stills.cancelAll();
    state_->http.stop();
}

}  // namespace qjulia::explore
