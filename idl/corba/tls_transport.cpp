#include "idl/corba/tls_transport.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <omniORB4/CORBA.h>
#include <omniORB4/sslContext.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include "base/errors.hpp"

namespace fv::corba {
namespace {

template <class T, void (*Free)(T*)>
struct Freer {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Freer<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Freer<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Freer<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Freer<X509_STORE_CTX, X509_STORE_CTX_free>>;

/// OpenSSL's latest error, for a message.
std::string sslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no PEM data";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

Bio openPem(const std::string& file, const char* what) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) throw InvalidInput(std::string(what) + " '" + file + "' cannot be read");
  return bio;
}

/// Every certificate of the CA file; omniORB trusts each of them.
Store loadCa(const std::string& file) {
  Bio bio = openPem(file, "the CA file (--tls-ca)");
  Store store(X509_STORE_new());
  int count = 0;
  while (Cert ca{PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr)}) {
    X509_STORE_add_cert(store.get(), ca.get());
    ++count;
  }
  ERR_clear_error();  // the end of the file reads as an error
  if (count == 0) throw InvalidInput("the CA file (--tls-ca) '" + file + "' holds no PEM certificate");
  return store;
}

/// Gives OpenSSL the password from the environment; no password gives
/// nothing, so an encrypted key fails here instead of prompting on a
/// terminal a server does not have.
int passwordFromEnvironment(char* buffer, int size, int, void* asked) {
  *static_cast<bool*>(asked) = true;
  const char* password = std::getenv(kKeyPasswordVariable);
  if (!password) return 0;
  const int length = static_cast<int>(std::string(password).size());
  if (length >= size) return 0;
  std::copy(password, password + length, buffer);
  return length;
}

Key loadKey(BIO* bio, const std::string& file) {
  bool asked = false;
  Key key(PEM_read_bio_PrivateKey(bio, nullptr, passwordFromEnvironment, &asked));
  if (key) return key;
  const std::string what = "the key in '" + file + "' (--tls-cert)";
  if (asked && !std::getenv(kKeyPasswordVariable))
    throw InvalidInput(what + " is encrypted: set " + kKeyPasswordVariable + " to its password");
  if (asked) throw InvalidInput(what + " does not open with the password in " + kKeyPasswordVariable);
  throw InvalidInput(what + " cannot be read (" + sslError() + "); the file must hold the certificate and its key");
}

void requireSignedBy(X509_STORE* ca, X509* cert, const TlsConfig& tls) {
  StoreContext context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), ca, cert, nullptr);
  if (X509_verify_cert(context.get()) == 1) return;
  throw InvalidInput("the certificate '" + tls.certFile + "' is not valid for the CA '" + tls.caFile +
                     "': " + X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
}

void checkCertificate(const TlsConfig& tls, X509_STORE* ca) {
  Bio bio = openPem(tls.certFile, "the certificate file (--tls-cert)");
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) throw InvalidInput("the certificate file (--tls-cert) '" + tls.certFile + "' holds no PEM certificate");
  Key key = loadKey(bio.get(), tls.certFile);
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    throw InvalidInput("the key in '" + tls.certFile + "' is not the key of its certificate");
  requireSignedBy(ca, cert.get(), tls);
}

/// sslContext keeps the pointers: the strings live as long as the process.
const char* keep(const std::string& text) {
  static std::vector<std::unique_ptr<std::string>> kept;
  kept.push_back(std::make_unique<std::string>(text));
  return kept.back()->c_str();
}

/// "HOST" of corbaname::[iiop:][1.2@]HOST[:PORT][/...][#...]
std::string namingHost(const std::string& naming) {
  std::string rest = naming.substr(naming.find("::") == std::string::npos ? 0 : naming.find("::") + 2);
  if (rest.rfind("iiop:", 0) == 0) rest.erase(0, 5);
  if (const auto at = rest.find('@'); at != std::string::npos) rest.erase(0, at + 1);
  return rest.substr(0, rest.find_first_of(":/#"));
}

/// omniORB's log as it prints it, but for the line the SSL transport
/// (linked into every process) writes when a process is not configured for
/// it: a plain process's stderr carries no SSL notice it did not ask for.
void logButSslDisabledNotice(const char* message) {
  if (std::strstr(message, "SSL CA certificate location is not set")) return;
  std::fputs(message, stderr);
}

void handToOmniOrb(const TlsConfig& tls) {
  sslContext::certificate_authority_file = keep(tls.caFile);
  sslContext::key_file = keep(tls.certFile);
  const char* password = std::getenv(kKeyPasswordVariable);
  // omniORB 4.2 loads no key at all without a password ("sslContext
  // private key is not set"); a plain key opens with any.
  sslContext::key_file_password = keep(password ? password : "");
  // Both ends check the other: a caller without a certificate of the CA
  // is refused in the handshake, before any request is read.
  sslContext::verify_mode = SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT;
  // The servants read the caller's certificate (server/caller_identity.hpp).
  sslContext::full_peerdetails = true;
}

}  // namespace

void configureTls(const TlsConfig& tls) {
  if (!tls.enabled()) {
    if (!tls.certFile.empty()) throw InvalidInput("--tls-cert needs --tls-ca, the CA its peers are checked against");
    // A log function replaces a trace file: leave a configured one alone.
    if (!std::getenv("ORBtraceFile")) omniORB::setLogFunction(logButSslDisabledNotice);
    return;
  }
  omniORB::setLogFunction(nullptr);
  Store ca = loadCa(tls.caFile);
  // Every process presents one: servers refuse callers without, and
  // omniORB 4.2's SSL transport does not start without a key.
  if (tls.certFile.empty())
    throw InvalidInput("--tls-ca needs --tls-cert FILE, this process's certificate of the CA (scripts/make-certs)");
  checkCertificate(tls, ca.get());
  handToOmniOrb(tls);
}

std::vector<std::pair<std::string, std::string>> tlsOrbOptions(const std::string& naming) {
  if (naming.empty()) return {{"clientTransportRule", "* ssl"}};
  const std::string host = namingHost(naming);
  in_addr address{};
  if (host != "localhost" && inet_pton(AF_INET, host.c_str(), &address) != 1)
    throw InvalidInput("with --tls-ca give the naming service by its IPv4 address (corbaname::W.X.Y.Z:PORT), not '" +
                       host + "': plain TCP is allowed to that address only");
  // First match wins: the naming host may also serve skills over SSL.
  return {{"clientTransportRule", host + " ssl,tcp"}, {"clientTransportRule", "* ssl"}};
}

}  // namespace fv::corba
