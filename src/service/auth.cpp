#include "service/auth.hpp"

#include <algorithm>
#include <fstream>

#include "core/error.hpp"

namespace aiw {

std::vector<std::string> load_tokens(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(ErrorKind::Usage, "--token-file " + path + ": cannot read it");
  std::vector<std::string> tokens;
  for (std::string line; std::getline(in, line);) {
    const size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;
    const size_t b = line.find_last_not_of(" \t\r");
    const std::string t = line.substr(a, b - a + 1);
    if (t.size() < 16)
      fail(ErrorKind::Usage, "--token-file " + path +
                                 ": a token is shorter than 16 characters; use a long random one " +
                                 "(e.g. `openssl rand -hex 32`)");
    if (t.find_first_of(" \t") != std::string::npos)
      fail(ErrorKind::Usage, "--token-file " + path + ": a token contains a space; write one token per line");
    tokens.push_back(t);
  }
  if (tokens.empty()) fail(ErrorKind::Usage, "--token-file " + path + ": no token in it; write one token per line");
  return tokens;
}

bool constant_time_equal(const std::string& a, const std::string& b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  const size_t n = std::max(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= unsigned(x ^ y);
  }
  return diff == 0;
}

std::string bearer_token(const std::string& authorization) {
  const std::string prefix = "Bearer ";
  if (authorization.size() <= prefix.size() || authorization.compare(0, prefix.size(), prefix) != 0) return "";
  return authorization.substr(prefix.size());
}

bool token_allowed(const std::vector<std::string>& tokens, const std::string& token) {
  bool ok = false;
  for (const auto& t : tokens) ok |= constant_time_equal(t, token);
  return ok && !token.empty();
}

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0;
}

}  // namespace aiw
