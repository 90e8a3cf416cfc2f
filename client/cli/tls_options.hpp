#pragma once
// The SSL options, the same on every command that makes an ORB (serve,
// run, evaluate --naming, ask, click): docs/cli.md, docs/operations.md.
#include "idl/corba/tls_transport.hpp"

namespace CLI { class App; }

namespace fv {

/// --tls-ca FILE and --tls-cert FILE into `tls`. With --tls-ca every call
/// goes over SSL, plain TCP only to the naming service.
void addTlsOptions(CLI::App& command, corba::TlsConfig& tls);

}  // namespace fv
