// src/explore/api.cpp: the HTTP API (docs/explore.md), which the page itself uses.
#include <fmt/format.h>
#include <qjulia/error.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/explore/c_plane.h"
#include "src/explore/saves.h"
#include "src/explore/server_state.h"
#include "src/io/image_writer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::explore {

namespace {

// A query parameter that is not what it should be: 400.
class BadParameter : public std::invalid_argument {
  public:
    using std::invalid_argument::invalid_argument;
};

double numberParam(const HttpRequest& request, const std::string& name, double fallback,
                   double least, double most) {
    if (!request.hasParam(name)) return fallback;
    const std::string text = request.param(name);
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        throw BadParameter(fmt::format("{}={}: not a number", name, text));
    if (value < least || value > most)
        throw BadParameter(fmt::format("{}={}: must be in [{}, {}]", name, text, least, most));
    return value;
}

int intParam(const HttpRequest& request, const std::string& name, int fallback, int least,
             int most) {
    const double value = numberParam(request, name, fallback, least, most);
    if (value != std::floor(value))
        throw BadParameter(fmt::format("{}: must be a whole number", name));
    return int(value);
}

// n comma-separated numbers.
std::vector<double> listParam(const HttpRequest& request, const std::string& name,
                              std::vector<double> fallback) {
    if (!request.hasParam(name)) return fallback;
    const std::string text = request.param(name);
    std::vector<double> values;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        double value = 0;
        const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (error != std::errc() || end != item.data() + item.size() || !std::isfinite(value) ||
            std::abs(value) > 1e6)
            throw BadParameter(
                fmt::format("{}={}: expected numbers separated by commas", name, text));
        values.push_back(value);
    }
    if (values.size() != fallback.size())
        throw BadParameter(fmt::format("{}={}: expected {} numbers", name, text, fallback.size()));
    return values;
}

// Runs `handle`, turning the errors a request can cause into their JSON replies: 400 for the
// scene's errors (with line, column and key), limits and parameters; 409 for a render a newer
// frame superseded; 500 for failures of the machine.
template <typename Handle>
void answer(HttpResponse& response, Handle handle) {
    try {
        handle();
    } catch (const SceneError& e) {
        nlohmann::json body{{"error", "scene"},     {"message", e.message()}, {"line", e.line()},
                            {"column", e.column()}, {"key", e.key()},         {"file", e.file()},
                            {"text", e.what()}};
        response.setStatus(400);
        response.setContent(body.dump(), "application/json");
    } catch (const LimitError& e) {
        replyError(response, 400, "limit", e.what(), e.key());
    } catch (const MathError& e) {
        replyError(response, 400, "scene", e.what(), "fractal");
    } catch (const std::invalid_argument& e) {
        replyError(response, 400, "bad request", e.what());
    } catch (const Interrupted&) {
        replyError(response, 409, "superseded", "a newer frame of this view replaced it");
    } catch (const std::exception& e) {
        replyError(response, 500, "failure", e.what());
    } catch (...) {  // nothing may escape into the HTTP module (http.h)
        replyError(response, 500, "failure", "unknown error");
    }
}

// The request's scene: its body, at the size and samples its query asks for.
Scene sceneOfRequest(Server::State& s, const HttpRequest& request) {
    RequestSize size;
    const Limits& limits = s.options.limits;
    size.width = intParam(request, "width", 0, 1, 65535);
    size.height = intParam(request, "height", 0, 1, 65535);
    size.samples = intParam(request, "samples", 0, 1, limits.maxSamples);
    return requestScene(request.body(), "request", s.sceneFolder, size, limits);
}

void getScene(Server::State& s, const HttpRequest&, HttpResponse& response) {
    const Limits& l = s.options.limits;
    nlohmann::json body{
        {"name", s.sceneName},
        {"text", s.sceneText},
        {"scene", nlohmann::json::parse(scene::sceneAsJson(s.sceneText, s.sceneName))},
        {"limits",
         {{"maxPixels", l.maxPixels},
          {"maxSamples", l.maxSamples},
          {"maxIterations", l.maxIterations},
          {"maxMapSize", l.maxMapSize}}},
        {"saveDir", std::filesystem::absolute(s.options.saveDir).lexically_normal().string()},
        {"version", QJULIA_VERSION}};
    response.setContent(body.dump(), "application/json");
}

void postRender(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    const Scene scene = sceneOfRequest(s, request);
    const std::string view = request.param("view");
    if (view.size() > 64) throw BadParameter("view: at most 64 characters");
    const auto start = std::chrono::steady_clock::now();
    const RenderedImage image = s.renders.render(scene, view);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    response.setHeader("X-Qjulia-Render-Seconds", fmt::format("{:.6f}", image.renderSeconds));
    response.setHeader("X-Qjulia-Setup-Seconds", fmt::format("{:.6f}", image.setupSeconds));
    response.setHeader("X-Qjulia-Encode-Seconds", fmt::format("{:.6f}", image.encodeSeconds));
    response.setHeader("X-Qjulia-Kernel", image.kernel);
    response.setHeader("X-Qjulia-Size", fmt::format("{}x{}x{}", scene.image.width,
                                                    scene.image.height, scene.image.samples));
    response.setHeader(
        "Server-Timing",
        fmt::format("render;dur={:.3f}, encode;dur={:.3f}, total;dur={:.3f}",
                    image.renderSeconds * 1e3, image.encodeSeconds * 1e3, total * 1e3));
    response.setContent(image.png, "image/png");
}

void getCPlane(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    CPlaneView view;
    const std::vector<double> c = listParam(request, "c", {-0.2, 0.8, 0, 0});
    view.c = {c[0], c[1], c[2], c[3]};
    const std::string plane = request.hasParam("plane") ? request.param("plane") : "wx";
    if (!parsePlane(plane, view.axisA, view.axisB))
        throw BadParameter(fmt::format("plane={}: two different axes of w, x, y, z, as wx", plane));
    const std::vector<double> center = listParam(request, "center", {0, 0});
    view.centerA = center[0];
    view.centerB = center[1];
    view.span = numberParam(request, "span", 4, 1e-9, 100);
    view.size = intParam(request, "size", 256, 8, s.options.limits.maxMapSize);
    view.iterations = intParam(request, "iterations", 64, 1, s.options.limits.maxMapIterations);
    view.power = numberParam(request, "power", 2, 2, 1e6);
    view.bailout = numberParam(request, "bailout", 2, 1.0000001, 1e6);
    util::Framebuffer image = cPlaneImage(view);
    io::WriteRequest write;
    write.framebuffer = &image;
    write.metadata.version = QJULIA_VERSION;
    response.setContent(io::encodePng(write), "image/png");
}

void postSave(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    const Scene scene = sceneOfRequest(s, request);  // only a scene that renders is saved
    const std::string path =
        saveText(s.options.saveDir, request.param("name"), ".toml", scene.renderedText);
    nlohmann::json body{{"path", std::filesystem::absolute(path).lexically_normal().string()},
                        {"file", std::filesystem::path(path).filename().string()}};
    response.setContent(body.dump(), "application/json");
}

void postStill(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    Scene scene = sceneOfRequest(s, request);
    const std::string format = request.hasParam("format") ? request.param("format") : "png";
    if (format != "png" && format != "exr")
        throw BadParameter(fmt::format("format={}: png or exr", format));
    const std::string extension = "." + format;
    const std::string path =
        freshPath(s.options.saveDir, sanitizedStem(request.param("name"), extension), extension);
    scene.output.path = path;
    int id = 0;
    try {
        id = s.stills.start(scene, path);
    } catch (const std::runtime_error& e) {
        replyError(response, 409, "busy", e.what());
        return;
    }
    nlohmann::json body{{"id", id}, {"path", path}};
    response.setContent(body.dump(), "application/json");
}

void getStill(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    StillStatus status;
    if (!s.stills.status(intParam(request, "id", 0, 0, 1 << 30), status)) {
        replyError(response, 404, "not found", "no such still");
        return;
    }
    nlohmann::json body{{"state", status.state}, {"tilesDone", status.tilesDone},
                        {"tiles", status.tiles}, {"seconds", status.seconds},
                        {"path", status.path},   {"error", status.error}};
    response.setContent(body.dump(), "application/json");
}

void postStillCancel(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    if (!s.stills.cancel(intParam(request, "id", 0, 0, 1 << 30))) {
        replyError(response, 404, "not found", "no such still");
        return;
    }
    response.setContent("{}", "application/json");
}

// The finished still's file: the only file the server reads besides the opened scene and its
// meshes, and one it wrote itself.
void getStillFile(Server::State& s, const HttpRequest& request, HttpResponse& response) {
    StillStatus status;
    if (!s.stills.status(intParam(request, "id", 0, 0, 1 << 30), status) ||
        status.state != "done") {
        replyError(response, 404, "not found", "no finished still of that id");
        return;
    }
    std::ifstream in(status.path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    if (!in) throw IoError("cannot read " + status.path);
    const bool exr = status.path.size() > 4 && status.path.substr(status.path.size() - 4) == ".exr";
    response.setHeader("Content-Disposition",
                       fmt::format("attachment; filename=\"{}\"",
                                   std::filesystem::path(status.path).filename().string()));
    response.setContent(bytes.str(), exr ? "image/x-exr" : "image/png");
}

}  // namespace

void addApiRoutes(Server::State& s) {
    using Handler = void (*)(Server::State&, const HttpRequest&, HttpResponse&);
    auto route = [&s](Handler handler) {
        return [&s, handler](const HttpRequest& request, HttpResponse& response) {
            answer(response, [&] { handler(s, request, response); });
        };
    };
    HttpServer& http = *s.http;
    http.get("/api/scene", route(getScene));
    http.post("/api/render", route(postRender));
    http.get("/api/cplane", route(getCPlane));
    http.post("/api/save", route(postSave));
    http.post("/api/still", route(postStill));
    http.get("/api/still", route(getStill));
    http.post("/api/still/cancel", route(postStillCancel));
    http.get("/api/still/file", route(getStillFile));
}

}  // namespace qjulia::explore
