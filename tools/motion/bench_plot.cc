// Runs tools/plot/plot_rd.py (copied to build/share/motion/ by the build) with
// python3 and matplotlib from Debian.
#include "bench_plot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

namespace motion::cli {
namespace {

// build/share/motion/plot_rd.py beside build/bin/motion, else the source tree's.
std::string plot_script() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path p = exe.parent_path().parent_path() / "share" / "motion" / "plot_rd.py";
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
  }
  return MOTION_PLOT_SCRIPT;
}

}  // namespace

int bench_plot(const Args& args) {
  if (args.positional.size() != 3) {
    return usage_fail("bench", "bench plot takes a CSV file and an output PNG");
  }
  const std::string script = plot_script();
  const pid_t pid = fork();
  if (pid < 0) return fail(Status(ErrorCode::kIo, "cannot start python3"));
  if (pid == 0) {
    execl("/usr/bin/python3", "python3", script.c_str(), args.positional[1].c_str(), args.positional[2].c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) return fail(Status(ErrorCode::kIo, "python3 did not finish"));
  if (WEXITSTATUS(status) == 127)
    return fail(Status(ErrorCode::kIo, "/usr/bin/python3 is not installed (bash scripts/setup)"));
  return WEXITSTATUS(status) == 0 ? 0 : kExitFailure;
}

}  // namespace motion::cli
