#include "idl/corba/giop_address.hpp"

#include <algorithm>
#include <cctype>

namespace fv::corba {

bool parseGiopAddress(const std::string& address, GiopAddress& out) {
  for (const std::string prefix : {"giop:tcp:", "giop:ssl:"}) {
    if (address.rfind(prefix, 0) != 0) continue;
    const std::string rest = address.substr(prefix.size());
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0 || (rest.front() == '[' && rest[colon - 1] != ']')) return false;
    const std::string digits = rest.substr(colon + 1);
    if (digits.empty() || digits.size() > 5 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return false;
    out.host = rest.substr(0, colon);
    out.port = std::stoi(digits);
    return out.port <= 65535;
  }
  return false;
}

bool isOnThisHost(const std::string& peer, const std::string& own) {
  const auto starts = [&](const char* prefix) { return peer.rfind(prefix, 0) == 0; };
  if (peer.empty() || starts("giop:unix:")) return true;
  GiopAddress from, to;
  if (!parseGiopAddress(peer, from)) return false;
  const std::string& h = from.host;
  if (h.rfind("127.", 0) == 0 || h == "[::1]" || h.rfind("[::ffff:127.", 0) == 0) return true;
  return parseGiopAddress(own, to) && to.host == h;
}

}  // namespace fv::corba
