// The options of every command that opens a store, for stores behind URLs:
// --header, --cacert, --insecure, --http2-prior-knowledge. They set the
// process-wide request options (store/remote/request_options.h) once the
// command line is parsed; $LENSWAVE_HTTP_HEADERS adds headers too.
#pragma once
#include <CLI/CLI.hpp>

namespace lw::cli {

void add_request_flags(CLI::App* cmd);

}  // namespace lw::cli
