// The hostile-input suite's launcher (tests/hostile/measure.py): runs one command with a
// timeout and prints its exit status, wall time and peak RSS.
//
//   measured_run TIMEOUT_SECONDS OUT ERR PROGRAM [ARG...]
//
// stdout and stderr of PROGRAM go to the files OUT and ERR, stdin is /dev/null. Prints
// one line "STATUS TIMED_OUT SECONDS MAXRSS_KB": STATUS the exit code or -signal,
// TIMED_OUT 1 when it was killed (SIGKILL) after TIMEOUT_SECONDS. A program forked from
// Python starts with Python's resident pages, and exec carries the peak of the old address
// space into ru_maxrss; forked from this small program instead, its ru_maxrss is its own.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace {

double now() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

int redirect(const char* path, int fd, int flags) {
  const int f = open(path, flags, 0644);
  return f < 0 || dup2(f, fd) < 0 ? -1 : close(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: measured_run TIMEOUT_SECONDS OUT ERR PROGRAM [ARG...]\n");
    return 2;
  }
  const double timeout = std::atof(argv[1]);
  const double start = now();
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("measured_run: fork");
    return 2;
  }
  if (pid == 0) {
    if (redirect("/dev/null", 0, O_RDONLY) < 0 || redirect(argv[2], 1, O_WRONLY | O_CREAT | O_TRUNC) < 0 ||
        redirect(argv[3], 2, O_WRONLY | O_CREAT | O_TRUNC) < 0) {
      std::perror("measured_run: redirect");
      _exit(127);
    }
    execvp(argv[4], argv + 4);
    std::perror("measured_run: exec");
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  bool timed_out = false;
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (done < 0) {
      std::perror("measured_run: wait4");
      return 2;
    }
    if (!timed_out && now() - start > timeout) {
      kill(pid, SIGKILL);
      timed_out = true;
    }
    const timespec pause{0, 1000000};  // 1 ms
    nanosleep(&pause, nullptr);
  }
  const double seconds = now() - start;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  std::printf("%d %d %.6f %ld\n", code, timed_out ? 1 : 0, seconds, usage.ru_maxrss);
  return 0;
}
