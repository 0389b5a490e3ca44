#include "cli/request_flags.h"

#include <memory>
#include <stdexcept>

#include "store/remote/request_options.h"

namespace lw::cli {

void add_request_flags(CLI::App* cmd) {
  auto o = std::make_shared<RequestOptions>();
  cmd->add_option("--header", o->headers,
                  "Extra request header for a store URL, \"Name: value\" (repeatable; e.g. \"Authorization: Bearer "
                  "TOKEN\"); also one a line in $LENSWAVE_HTTP_HEADERS. Sent to the store's own host only")
      ->check([](const std::string& h) {
        try {
          check_header(h);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      })
      ->group("Remote stores (http://, https://, s3://)");
  cmd->add_option("--cacert", o->cacert, "PEM file of CAs to trust for https (default: the system's)")
      ->check(CLI::ExistingFile)
      ->group("Remote stores (http://, https://, s3://)");
  cmd->add_flag("--insecure", o->insecure, "Do not verify the server's TLS certificate (never the default)")
      ->group("Remote stores (http://, https://, s3://)");
  cmd->add_flag("--http2-prior-knowledge", o->http2_prior_knowledge,
                "Speak HTTP/2 on plain http without asking (h2c; https negotiates HTTP/2 by itself)")
      ->group("Remote stores (http://, https://, s3://)");
  cmd->parse_complete_callback([o] { set_request_options(*o); });
}

}  // namespace lw::cli
