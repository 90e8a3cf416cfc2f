#pragma once
// omniORB's SSL transport for callers across hosts (docs/operations.md, Who
// may call). One process's project CA and its own certificate and key are
// checked here, so a wrong file is named before the ORB starts, and then
// handed to omniORB's sslContext, which must be set before ORB_init.
#include <string>
#include <utility>
#include <vector>

namespace fv::corba {

/// The password of an encrypted key: from the environment, never from the
/// command line, where every user of the host could read it in ps.
constexpr const char* kKeyPasswordVariable = "FRIEND_VISION_TLS_KEY_PASSWORD";

struct TlsConfig {
  std::string caFile;    ///< the project CA (PEM); empty: no SSL, plain TCP
  std::string certFile;  ///< this process's certificate and its key in one PEM (scripts/make-certs); needed with caFile
  bool enabled() const { return !caFile.empty(); }
};

/// Checks the files (readable, the certificate signed by the CA, the key
/// its own, the password right) and gives them to omniORB; both ends check
/// the other's certificate against the CA (SSL_VERIFY_PEER |
/// SSL_VERIFY_FAIL_IF_NO_PEER_CERT). Without TLS, nothing. Throws
/// fv::InvalidInput naming the file and what is wrong.
void configureTls(const TlsConfig& tls);

/// ORB options that keep a TLS process's calls on SSL: every address over
/// ssl only, but the naming service's host, whose omniNames (a Debian
/// program without the SSL transport) answers on plain TCP. Throws
/// fv::InvalidInput when the naming host is not an IPv4 address or
/// localhost (the only forms omniORB's transport rules match).
std::vector<std::pair<std::string, std::string>> tlsOrbOptions(const std::string& naming);

}  // namespace fv::corba
