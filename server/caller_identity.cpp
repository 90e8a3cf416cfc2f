#include "server/caller_identity.hpp"

#include <omniORB4/callHandle.h>
#include <omniORB4/sslContext.h>
#include <openssl/bio.h>
#include <openssl/x509.h>

#include <algorithm>

#include "idl/corba/giop_address.hpp"

namespace fv::corba {
namespace {

thread_local std::optional<Caller> current;
thread_local std::string currentAddress;  ///< the caller's peer address, "" in process
thread_local std::string currentOwnAddress;  ///< this end of the caller's connection

std::string text(X509_NAME* name) {
  BIO* bio = BIO_new(BIO_s_mem());
  X509_NAME_print_ex(bio, name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long length = BIO_get_mem_data(bio, &data);
  std::string out(data, static_cast<std::size_t>(length));
  BIO_free(bio);
  return out;
}

std::vector<std::string> unitsOf(X509_NAME* name) {
  std::vector<std::string> units;
  for (int at = -1; (at = X509_NAME_get_index_by_NID(name, NID_organizationalUnitName, at)) >= 0;) {
    unsigned char* utf8 = nullptr;
    const int length = ASN1_STRING_to_UTF8(&utf8, X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, at)));
    if (length < 0) continue;
    units.emplace_back(reinterpret_cast<char*>(utf8), static_cast<std::size_t>(length));
    OPENSSL_free(utf8);
  }
  return units;
}

/// With TLS the server listens on SSL only (initOrb refuses anything else)
/// and sslContext::full_peerdetails is set (configureTls), so a connection's
/// details are sslContext::PeerDetails; without TLS there are none.
std::optional<Caller> callerOf(omniCallHandle& handle) {
  auto* details = static_cast<sslContext::PeerDetails*>(handle.peerdetails());
  if (!details || !details->cert() || !details->verified()) return std::nullopt;
  X509_NAME* subject = X509_get_subject_name(details->cert());
  return Caller{text(subject), unitsOf(subject)};
}

}  // namespace

CallerScope::CallerScope(omniCallHandle& handle)
    : outer_(std::move(current)), outerAddress_(std::move(currentAddress)), outerOwnAddress_(std::move(currentOwnAddress)) {
  current = callerOf(handle);
  const char* address = handle.peeraddress();
  const char* own = handle.myaddress();
  currentAddress = address ? address : "";
  currentOwnAddress = own ? own : "";
}

CallerScope::~CallerScope() {
  current = std::move(outer_);
  currentAddress = std::move(outerAddress_);
  currentOwnAddress = std::move(outerOwnAddress_);
}

std::string callerAddress() { return currentAddress; }

std::string callerHost() {
  if (callerOnThisHost()) return "this host";
  GiopAddress from;
  return parseGiopAddress(currentAddress, from) ? from.host : "";
}

bool callerOnThisHost() { return isOnThisHost(currentAddress, currentOwnAddress); }

std::string refusalOf(const std::string& operation, const std::string& role) {
  if (!current) return operation + " needs a client certificate with OU=" + role + "; the caller presented none";
  const auto& units = current->units;
  if (std::find(units.begin(), units.end(), role) != units.end()) return "";
  return operation + " needs a client certificate with OU=" + role + "; the caller's is " + current->subject;
}

}  // namespace fv::corba
