// src/explore/server_state.h: what the server's handlers share. Internal to src/explore.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "src/explore/http.h"
#include "src/explore/renders.h"
#include "src/explore/server.h"
#include "src/explore/stills.h"

namespace qjulia::explore {

struct Server::State {
    ServerOptions options;
    std::string token;
    std::string sceneName;    // what messages call the opened scene
    std::string sceneFolder;  // where meshes may come from
    std::string sceneText;    // the opened scene as rendered (scene_loader.h)
    int port = 0;
    std::vector<std::string> hosts;    // allowed Host values
    std::unique_ptr<HttpServer> http;  // from the HTTP module (http.h)
    Renders renders;
    Stills stills;
};

// The API's routes (api.cpp).
void addApiRoutes(Server::State& state);

// A JSON error reply.
void replyError(HttpResponse& response, int status, const std::string& kind,
                const std::string& message, const std::string& key = "");

}  // namespace qjulia::explore
