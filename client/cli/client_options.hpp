#pragma once
// The options every client of the naming service shares (run, ask, click,
// hmi, evaluate --naming, scene export --naming), and serve's SSL ones:
// docs/cli.md, docs/operations.md.
#include "client/skill_client/skills_address.hpp"
#include "idl/corba/tls_transport.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace fv {

/// --tls-ca FILE and --tls-cert FILE into `tls`. With --tls-ca every call
/// goes over SSL, plain TCP only to the naming service.
void addTlsOptions(CLI::App& command, corba::TlsConfig& tls);

/// --naming (required unless `namingHelp` says what its absence means),
/// --root, the SSL options and --heal-within SECONDS into `address`: one
/// heal policy for every client. Answers the --naming option.
CLI::Option* addSkillsAddressOptions(CLI::App& command, SkillsAddress& address, const char* namingHelp = nullptr);

}  // namespace fv
