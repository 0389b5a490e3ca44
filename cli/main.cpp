// lenswave: the command-line front end. Thin glue over io/ and wavelet/;
// every error is one line "lenswave: <command>: <file>: <reason>".
#include <cstdio>
#include <exception>
#include <new>

#include "cli/address_space_limit.h"
#include "cli/commands.h"
#include "cli/huge_page_heap.h"

int main(int argc, char** argv) {
  // Every command but info, filters and help, which touch too little memory
  // to gain from it.
  if (argc > 1 && argv[1][0] != '-' && !lw::cli::is_light_command(argv[1])) lw::cli::use_huge_page_heap(argv);
  lw::cli::fit_to_address_space_limit();
  CLI::App app{"Lenswave: balanced wavelet transforms of large images for focus+context viewing."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every command");
  lw::cli::add_filters(app);
  lw::cli::add_build(app);
  lw::cli::add_reconstruct(app);
  lw::cli::add_roi(app);
  lw::cli::add_info(app);
  lw::cli::add_verify(app);
  lw::cli::add_merge(app);
  lw::cli::add_plan(app);
  lw::cli::add_build_task(app);
  lw::cli::add_compress(app);
  lw::cli::add_export(app);
  lw::cli::add_contours(app);
  lw::cli::add_tile(app);
  lw::cli::add_curve(app);
  lw::cli::add_view(app);
  lw::cli::add_bench(app);
  if (argc > 1) {
    const std::string unknown = lw::cli::unknown_command_error(app, argv[1]);
    if (!unknown.empty()) {
      std::fprintf(stderr, "%s\n", unknown.c_str());
      return static_cast<int>(CLI::ExitCodes::ExtrasError);
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and friends print as CLI11 prints them; real errors get one line.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    const std::string cmd = app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name();
    std::fprintf(stderr, "%s\n", lw::cli::one_line_usage_error(cmd, e).c_str());
    return e.get_exit_code();
  } catch (const std::bad_alloc&) {
    // Commands that stream say what they need (reconstruct, verify); the
    // rest still hold a whole slice (compress --l2-error says so itself).
    const char* cmd = app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name().c_str();
    std::fprintf(stderr,
                 "lenswave: %s: out of memory (this command holds a whole slice: try a smaller store, or 'lenswave "
                 "roi' for a window)\n",
                 cmd);
    return 1;
  } catch (const std::exception& e) {
    const char* cmd = app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name().c_str();
    std::fprintf(stderr, "lenswave: %s: %s\n", cmd, e.what());
    return 1;
  }
  return 0;
}
