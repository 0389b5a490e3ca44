// `lenswave view STORE [viewer options]`: starts lenswave-view with the same
// arguments (found next to this program, in the build tree, or on PATH).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "cli/commands.h"

namespace lw::cli {

void add_view(CLI::App& app) {
  auto* cmd = app.add_subcommand("view", "Open the focus+context viewer (same as lenswave-view; see lenswave-view --help)");
  cmd->prefix_command();  // everything after 'view' goes to the viewer as is
  cmd->callback([cmd] {
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
    std::vector<std::string> args = {"lenswave-view"};
    for (const std::string& a : cmd->remaining()) args.push_back(a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (const auto& p : {self.parent_path() / "lenswave-view", self.parent_path().parent_path() / "viewer" / "lenswave-view"})
      if (std::filesystem::exists(p)) execv(p.c_str(), argv.data());
    execvp("lenswave-view", argv.data());
    throw std::runtime_error(std::string("cannot start lenswave-view: ") + std::strerror(errno) +
                             " (build it, or put it on PATH)");
  });
}

}  // namespace lw::cli
