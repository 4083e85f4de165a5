// src/explore/server.h: qjulia explore's HTTP server: one page, its API, and their guards.
//
// It serves the page (HTML, CSS and JavaScript modules built into the binary, no CDN) and the
// API the page uses, documented in docs/explore.md: renders of scenes as PNG, the map of c,
// saved scenes and full-quality stills. Every request must name the server's own Host (and
// Origin, when it has one) and carry the token (guard.h); bodies are at most 1 MiB and each
// request's work is bounded (request_scene.h). Built on cpp-httplib (in the HTTP module, http.h),
// whose thread pool lets a
// slow client hold only its own thread, for at most the read and write timeouts.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "src/explore/request_scene.h"

namespace qjulia::explore {

struct ServerOptions {
    std::string scenePath;  // the scene the page opens with; empty: the built-in default scene
    std::string bind = "127.0.0.1";
    int port = 8765;  // 0: any free port
    std::string saveDir = ".";
    std::vector<std::string> allowHosts;  // more names the Host header may give
    std::string token;                    // empty: a random one
    Limits limits;
};

// Request bodies (scenes) are at most this.
constexpr std::size_t kMaxBodyBytes = std::size_t(1) << 20;

class Server {
  public:
    // Reads the opened scene. Throws SceneError, MathError or std::runtime_error for a bad or
    // unreadable scene, UsageError for a save folder that is not a directory.
    explicit Server(ServerOptions options);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    // Loads the HTTP module (http.h) and binds the port (the one chosen, for port 0, is
    // returned). Throws IoError when it cannot do either.
    int bind();
    // http://HOST:PORT/?token=TOKEN, HOST as a browser on this machine reaches it.
    std::string url() const;
    // Serves until stop().
    void run();
    // From any thread: cancels the renders in flight and ends run() once the requests being
    // answered are done.
    void stop();

    struct State;  // the handlers' shared state (server_state.h)

  private:
    std::unique_ptr<State> state_;
};

}  // namespace qjulia::explore
