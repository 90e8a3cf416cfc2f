#pragma once
// The servers a client trusts (docs/operations.md, The naming service
// guarded). omniNames has no access control: anyone who reaches its port
// can rebind FRIEND/Vision/DefineROI to an object of its own. A client with
// an allow-list checks, before its first call, that every address the
// reference it resolved names is one of the listed servers; an impostor's
// reference is refused with the addresses it named.
#include <string>
#include <vector>

namespace fv {

class ServerAllowList {
 public:
  /// Entries "HOST" (any port) or "HOST:PORT" ("[::1]:7001" for IPv6), as
  /// the servers advertise themselves (serve --endpoint). InvalidInput for
  /// an entry that is neither. No entries: every server is allowed.
  explicit ServerAllowList(const std::vector<std::string>& entries = {});

  bool empty() const { return entries_.empty(); }

  /// Why the object bound as `name`, at `endpoints` (corba::endpointsOf),
  /// is refused; "" when every endpoint is allowed (or the list is empty).
  /// A reference with no address, or a Unix socket's, is refused too.
  std::string refusalOf(const std::vector<std::string>& endpoints, const std::string& name) const;

 private:
  struct Entry {
    std::string host;
    int port = 0;  ///< 0: any
  };
  bool allows(const std::string& endpoint) const;
  std::vector<Entry> entries_;
  std::string text_;  ///< the list as given, for messages
};

}  // namespace fv
