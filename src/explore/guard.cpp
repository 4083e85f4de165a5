// src/explore/guard.cpp
#include "src/explore/guard.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <random>

namespace qjulia::explore {

std::string randomToken() {
    std::random_device device;  // /dev/urandom on Linux
    std::string token;
    for (int i = 0; i < 4; ++i) token += fmt::format("{:08x}", device());
    return token;
}

bool sameToken(const std::string& a, const std::string& b) {
    if (a.size() != b.size() || a.empty()) return false;
    unsigned char difference = 0;
    for (std::size_t i = 0; i < a.size(); ++i) difference |= (unsigned char)(a[i] ^ b[i]);
    return difference == 0;
}

std::string bearerToken(const std::string& authorization) {
    const std::string prefix = "Bearer ";
    if (authorization.compare(0, prefix.size(), prefix) != 0) return {};
    return authorization.substr(prefix.size());
}

std::string cookieValue(const std::string& cookieHeader, const std::string& name) {
    std::size_t at = 0;
    while (at < cookieHeader.size()) {
        std::size_t end = cookieHeader.find(';', at);
        if (end == std::string::npos) end = cookieHeader.size();
        std::size_t start = cookieHeader.find_first_not_of(' ', at);
        if (start < end) {
            const std::string pair = cookieHeader.substr(start, end - start);
            const std::size_t equals = pair.find('=');
            if (equals != std::string::npos && pair.substr(0, equals) == name)
                return pair.substr(equals + 1);
        }
        at = end + 1;
    }
    return {};
}

std::vector<std::string> allowedHosts(const std::string& bindAddress, int port,
                                      const std::vector<std::string>& extraNames) {
    std::vector<std::string> names{"127.0.0.1", "localhost", "[::1]"};
    // A wildcard bind is no name a browser sends; a concrete address is.
    if (bindAddress != "0.0.0.0" && bindAddress != "::" && !bindAddress.empty())
        names.push_back(bindAddress.find(':') != std::string::npos ? "[" + bindAddress + "]"
                                                                   : bindAddress);
    names.insert(names.end(), extraNames.begin(), extraNames.end());
    std::vector<std::string> hosts;
    for (const std::string& name : names) {
        const std::string host = fmt::format("{}:{}", name, port);
        if (std::find(hosts.begin(), hosts.end(), host) == hosts.end()) hosts.push_back(host);
    }
    return hosts;
}

std::string hostOrOriginRefusal(const std::vector<std::string>& hosts, const std::string& host,
                                const std::string& origin, bool hasOrigin) {
    std::string lowered = host;
    std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (std::find(hosts.begin(), hosts.end(), lowered) == hosts.end())
        return fmt::format("Host '{}' is not this server (it answers to {})", host,
                           fmt::join(hosts, ", "));
    if (!hasOrigin) return {};
    for (const std::string& allowed : hosts)
        if (origin == "http://" + allowed) return {};
    return fmt::format("Origin '{}' is not this server's page", origin);
}

}  // namespace qjulia::explore
