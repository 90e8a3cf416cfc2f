#include "client/skill_client/server_allow_list.hpp"

#include <algorithm>
#include <cctype>

#include "base/errors.hpp"
#include "idl/corba/giop_address.hpp"

namespace fv {

namespace {

/// "HOST:PORT" -> host and port (0 when absent); false when malformed.
bool splitHostPort(const std::string& text, std::string& host, int& port) {
  std::string rest = text;
  port = 0;
  const std::size_t colon = rest.rfind(':');
  const bool bracketed = !rest.empty() && rest.front() == '[';
  const bool hasPort = colon != std::string::npos && (!bracketed || colon > rest.find(']'));
  if (hasPort) {
    const std::string digits = rest.substr(colon + 1);
    if (digits.empty() || digits.size() > 5 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return false;
    port = std::stoi(digits);
    if (port < 1 || port > 65535) return false;
    rest = rest.substr(0, colon);
  }
  host = rest;
  std::transform(host.begin(), host.end(), host.begin(), [](unsigned char c) { return std::tolower(c); });
  return !host.empty() && host.find_first_of(" /") == std::string::npos;
}

}  // namespace

ServerAllowList::ServerAllowList(const std::vector<std::string>& entries) {
  for (const std::string& e : entries) {
    Entry entry;
    if (e.size() > 300 || !splitHostPort(e, entry.host, entry.port))
      throw InvalidInput("allowed server '" + e.substr(0, 80) + "': expected HOST or HOST:PORT (e.g. 10.0.0.2:7001)");
    entries_.push_back(entry);
    text_ += (text_.empty() ? "" : ",") + e;
  }
}

bool ServerAllowList::allows(const std::string& endpoint) const {
  corba::GiopAddress at;
  if (!corba::parseGiopAddress(endpoint, at)) return false;  // a Unix socket, or a transport the list cannot name
  std::string host = at.host;
  const int port = at.port;
  std::transform(host.begin(), host.end(), host.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.host == host && (e.port == 0 || e.port == port); });
}

std::string ServerAllowList::refusalOf(const std::vector<std::string>& endpoints, const std::string& name) const {
  if (entries_.empty()) return "";
  std::string refused;
  for (const std::string& endpoint : endpoints)
    if (!allows(endpoint)) refused += (refused.empty() ? "" : ", ") + endpoint.substr(0, 120);
  if (endpoints.empty()) refused = "no address";
  if (refused.empty()) return "";
  return name + " is bound to a server at " + refused + ", which is not an allowed server (--allow-servers " + text_ +
         "): refused, an impostor or a server left out of the list";
}

}  // namespace fv
