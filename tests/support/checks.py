"""What the Python test scripts share: counted checks, running a program, the summary.

    sys.path.insert(0, <tests/support>); from checks import Checks
    checks = Checks(); check = checks.check
    ...
    sys.exit(checks.summary())
"""
import os
import subprocess


def in_ci():
    """True under CI: the variable CI set to anything non-empty (CI=true, CI=1, CI=yes...).
    There a missing corpus or a skipped check fails instead of skipping."""
    return bool(os.environ.get("CI"))


class Checks:
    def __init__(self, echo=False):
        self.passed = 0
        self.failures = []
        self.echo = echo  # print each failure as it happens

    def check(self, cond, what):
        """Records cond (a failure says `what`); returns it as a bool."""
        if cond:
            self.passed += 1
        else:
            self.failures.append(what)
            if self.echo:
                print("FAIL", what)
        return bool(cond)

    def run(self, program, *args, timeout=120):
        """Runs `program args...`, capturing text output; a kill by signal is a failure."""
        p = subprocess.run([program, *args], capture_output=True, text=True, timeout=timeout)
        if p.returncode < 0:
            self.failures.append(f"{program} {' '.join(args)}: killed by signal {-p.returncode}")
        return p

    def summary(self, echo_failures=True):
        """Prints the failures and "N passed, N failed"; returns the exit status."""
        if echo_failures and not self.echo:
            for f in self.failures:
                print("FAIL:", f)
        print(f"{self.passed} passed, {len(self.failures)} failed")
        return 1 if self.failures else 0
