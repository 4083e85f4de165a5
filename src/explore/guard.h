// src/explore/guard.h: who may talk to qjulia explore's server: the token, Host and Origin.
//
// The server runs on shared machines and is reached through SSH tunnels, so every request must
// carry a random token (a query parameter, a bearer header, or for the page's own files the
// cookie the page sets), and its Host and Origin must name the server itself: a web page of
// another site that points a name of its own at 127.0.0.1 (DNS rebinding) sends its own Host,
// and a cross-site form or fetch sends its own Origin.
#pragma once

#include <string>
#include <vector>

namespace qjulia::explore {

// 32 hex digits from the system's random source.
std::string randomToken();

// Whether a and b are equal, in time that does not depend on where they first differ.
bool sameToken(const std::string& a, const std::string& b);

// The token an Authorization header carries ("Bearer T"), or empty.
std::string bearerToken(const std::string& authorization);

// The value of cookie `name` in a Cookie header, or empty.
std::string cookieValue(const std::string& cookieHeader, const std::string& name);

// The Host values the server answers to: loopback's names, the bound address and the extra
// names given (--allow-host), each with the port.
std::vector<std::string> allowedHosts(const std::string& bindAddress, int port,
                                      const std::vector<std::string>& extraNames);

// Why a request with these headers is refused, or empty when it may go on. `origin` is empty
// when the request has none (same-origin GETs, curl); a present Origin must be
// http://<an allowed host>.
std::string hostOrOriginRefusal(const std::vector<std::string>& hosts, const std::string& host,
                                const std::string& origin, bool hasOrigin);

}  // namespace qjulia::explore
