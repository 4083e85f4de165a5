// src/explore/http.h: the HTTP server qjulia explore runs on, and the module that provides it.
//
// Debian's cpp-httplib is a compiled library built with OpenSSL and Brotli, and linking it made
// every command (a render, --version) load libssl, libcrypto and three Brotli libraries, and run
// OpenSSL's start-up, for a server only `qjulia explore` starts. So the server is cpp-httplib
// behind this interface, built into a module, libqjulia_http.so, which httpModule() opens the
// first time explore needs it. As with the OpenImageIO module (src/io/oiio_module.h), the module
// is built with the executable by the same compiler, so C++ types cross between the two;
// exceptions do not: handlers must not throw, and the module reports its failures by result.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace qjulia::explore {

// Bumped whenever HttpModule or the types it passes change: a module from another build is
// refused instead of misread.
constexpr int kHttpModuleInterface = 2;

// What a handler reads of a request. Header names compare without regard to case.
class HttpRequest {
  public:
    virtual ~HttpRequest() = default;
    virtual const std::string& path() const = 0;
    virtual const std::string& body() const = 0;
    virtual bool hasHeader(const std::string& name) const = 0;
    virtual std::string header(const std::string& name) const = 0;  // empty when absent
    virtual bool hasParam(const std::string& name) const = 0;       // the query's
    virtual std::string param(const std::string& name) const = 0;   // empty when absent
    // The route pattern's capture group `group` (1 is the first).
    virtual std::string match(std::size_t group) const = 0;
};

// What a handler writes: 200 and no body unless it says otherwise.
class HttpResponse {
  public:
    virtual ~HttpResponse() = default;
    virtual void setStatus(int status) = 0;
    virtual void setHeader(const std::string& name, const std::string& value) = 0;
    virtual void setContent(const std::string& body, const std::string& contentType) = 0;
};

using HttpHandler = std::function<void(const HttpRequest&, HttpResponse&)>;
// Runs before routing: true when it answered the request itself (a refusal), which then goes
// to no route.
using HttpGuard = std::function<bool(const HttpRequest&, HttpResponse&)>;

struct HttpSettings {
    std::size_t threads = 8;
    std::size_t maxBodyBytes = std::size_t(1) << 20;
    int readTimeoutSeconds = 10, writeTimeoutSeconds = 10, keepAliveSeconds = 5;
    std::vector<std::pair<std::string, std::string>> defaultHeaders;  // on every response
};

// One server: set up, bind, then listen until stop().
class HttpServer {
  public:
    virtual ~HttpServer() = default;
    virtual void guard(HttpGuard guard) = 0;
    // `pattern` is a regular expression matched against the whole path.
    virtual void get(const std::string& pattern, HttpHandler handler) = 0;
    virtual void post(const std::string& pattern, HttpHandler handler) = 0;
    // The port bound (the one chosen when `port` is 0), or -1 when the address cannot be bound.
    // SO_REUSEADDR only, so a second server on a port in use fails instead of sharing it.
    virtual int bind(const std::string& host, int port) = 0;
    // Serves the bound port until stop(); false when listening failed.
    virtual bool listen() = 0;
    // From any thread; listen() returns once the requests being answered are done.
    virtual void stop() = 0;
};

struct HttpModule {
    int interface = 0;  // kHttpModuleInterface
    std::unique_ptr<HttpServer> (*createServer)(const HttpSettings& settings) = nullptr;
};

// The module, loaded on the first call. Throws IoError saying where it looked and why it could
// not load it.
const HttpModule& httpModule();

// Where httpModule() loads the module from: $QJULIA_HTTP_MODULE when set, else beside the
// executable (a build folder), else the installed lib/qjulia folder relative to it.
std::string httpModulePath();

}  // namespace qjulia::explore

// The module's one exported symbol.
extern "C" const qjulia::explore::HttpModule* qjulia_http_module();
