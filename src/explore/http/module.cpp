// src/explore/http/module.cpp: libqjulia_http.so: src/explore/http.h's server on cpp-httplib, and
// the module's one exported symbol.
#include <httplib.h>
#include <sys/socket.h>

#include <exception>
#include <nlohmann/json.hpp>

#include "src/explore/http.h"

namespace qjulia::explore::http {

namespace {

class Request final : public HttpRequest {
  public:
    explicit Request(const httplib::Request& request) : request_(request) {}
    const std::string& path() const override { return request_.path; }
    const std::string& body() const override { return request_.body; }
    bool hasHeader(const std::string& name) const override { return request_.has_header(name); }
    std::string header(const std::string& name) const override {
        return request_.get_header_value(name);
    }
    bool hasParam(const std::string& name) const override { return request_.has_param(name); }
    std::string param(const std::string& name) const override {
        return request_.get_param_value(name);
    }
    std::string match(std::size_t group) const override {
        return group < request_.matches.size() ? request_.matches[group].str() : std::string();
    }

  private:
    const httplib::Request& request_;
};

class Response final : public HttpResponse {
  public:
    explicit Response(httplib::Response& response) : response_(response) {}
    void setStatus(int status) override { response_.status = status; }
    void setHeader(const std::string& name, const std::string& value) override {
        response_.set_header(name, value);
    }
    void setContent(const std::string& body, const std::string& contentType) override {
        response_.set_content(body, contentType.c_str());
    }

  private:
    httplib::Response& response_;
};

// The executable's handlers catch what they throw (http.h); should anything still escape one,
// this answers 500 rather than letting cpp-httplib drop the connection without a word.
void answerInternalError(httplib::Response& response, const std::exception_ptr& error) {
    std::string what = "internal error";
    try {
        std::rethrow_exception(error);
    } catch (const std::exception& e) {
        what = e.what();
    } catch (...) {
    }
    response.status = 500;
    response.set_content(nlohmann::json{{"error", "internal"}, {"message", what}}.dump(),
                         "application/json");
}

class Server final : public HttpServer {
  public:
    explicit Server(const HttpSettings& settings) {
        const std::size_t threads = settings.threads;
        http_.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
        // SO_REUSEADDR alone: cpp-httplib's default adds SO_REUSEPORT, which lets a second
        // server share a port in use, taking half of its connections, instead of failing.
        http_.set_socket_options([](socket_t socket) {
            int yes = 1;
            ::setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
        });
        http_.set_payload_max_length(settings.maxBodyBytes);
        http_.set_read_timeout(settings.readTimeoutSeconds, 0);
        http_.set_write_timeout(settings.writeTimeoutSeconds, 0);
        http_.set_keep_alive_timeout(settings.keepAliveSeconds);
        httplib::Headers headers;
        for (const auto& [name, value] : settings.defaultHeaders) headers.emplace(name, value);
        http_.set_default_headers(headers);
        http_.set_exception_handler(
            [](const httplib::Request&, httplib::Response& response, std::exception_ptr error) {
                answerInternalError(response, error);
            });
    }

    void guard(HttpGuard guard) override {
        http_.set_pre_routing_handler([guard = std::move(guard)](const httplib::Request& request,
                                                                 httplib::Response& response) {
            Request in(request);
            Response out(response);
            return guard(in, out) ? httplib::Server::HandlerResponse::Handled
                                  : httplib::Server::HandlerResponse::Unhandled;
        });
    }
    void get(const std::string& pattern, HttpHandler handler) override {
        http_.Get(pattern, adapt(std::move(handler)));
    }
    void post(const std::string& pattern, HttpHandler handler) override {
        http_.Post(pattern, adapt(std::move(handler)));
    }
    int bind(const std::string& host, int port) override {
        if (port == 0) return http_.bind_to_any_port(host);
        return http_.bind_to_port(host, port) ? port : -1;
    }
    bool listen() override { return http_.listen_after_bind(); }
    void stop() override { http_.stop(); }

  private:
    static httplib::Server::Handler adapt(HttpHandler handler) {
        return [handler = std::move(handler)](const httplib::Request& request,
                                              httplib::Response& response) {
            Request in(request);
            Response out(response);
            handler(in, out);
        };
    }

    httplib::Server http_;
};

// Nothing may escape into the executable (http.h): std::bad_alloc included.
std::unique_ptr<HttpServer> createServer(const HttpSettings& settings) {
    try {
        return std::make_unique<Server>(settings);
    } catch (const std::exception&) {
        return nullptr;
    }
}

const HttpModule kModule{kHttpModuleInterface, createServer};

}  // namespace

}  // namespace qjulia::explore::http

extern "C" __attribute__((visibility("default"))) const qjulia::explore::HttpModule*
qjulia_http_module() {
    return &qjulia::explore::http::kModule;
}
