#include "client/cli/client_options.hpp"

#include <CLI/CLI.hpp>

namespace fv {

void addTlsOptions(CLI::App& command, corba::TlsConfig& tls) {
  command.add_option("--tls-ca", tls.caFile,
                     "the project CA (PEM, scripts/make-certs): SSL only, peers need a certificate of this CA");
  command.add_option("--tls-cert", tls.certFile,
                     "this process's certificate and key in one PEM (password: $FRIEND_VISION_TLS_KEY_PASSWORD)");
}

CLI::Option* addSkillsAddressOptions(CLI::App& command, SkillsAddress& address, const char* namingHelp) {
  CLI::Option* naming =
      command.add_option("--naming", address.naming, namingHelp ? namingHelp : "naming service, corbaname::HOST:PORT");
  if (!namingHelp) naming->required();
  command.add_option("--root", address.root, "first naming context")->capture_default_str();
  addTlsOptions(command, address.tls);
  command
      .add_option_function<double>(
          "--heal-within",
          [&address](double seconds) { address.healWithin = std::chrono::milliseconds(std::lround(seconds * 1000)); },
          "seconds a dead or restarting server or naming service is retried before a call fails (default " +
              std::to_string(kHealWithin.count()) + "; 0: the call's attempts only)")
      ->check(CLI::Range(0.0, 3600.0));
  command
      .add_option("--allow-servers", address.allowedServers,
                  "only call servers at these HOST or HOST:PORT (comma-separated; as `serve --endpoint` advertises "
                  "them): a name the naming service binds to any other is refused (default: any)")
      ->delimiter(',');
  return naming;
}

}  // namespace fv
