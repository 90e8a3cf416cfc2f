#include "client/cli/tls_options.hpp"

#include <CLI/CLI.hpp>

namespace fv {

void addTlsOptions(CLI::App& command, corba::TlsConfig& tls) {
  command.add_option("--tls-ca", tls.caFile,
                     "the project CA (PEM, scripts/make-certs): SSL only, peers need a certificate of this CA");
  command.add_option("--tls-cert", tls.certFile,
                     "this process's certificate and key in one PEM (password: $FRIEND_VISION_TLS_KEY_PASSWORD)");
}

}  // namespace fv
