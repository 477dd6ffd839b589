"""The ASan and UBSan runtimes that a program without them (Python, the sqlite3 shell) must
preload before it loads an extension built with MOTION_SANITIZE (the asan stage).

    is_sanitized(path) -> bool       whether the shared library at `path` links the ASan runtime
    runtime_preload() -> str         LD_PRELOAD's value: gcc's libasan.so and libubsan.so
"""
import subprocess


def is_sanitized(path):
    with open(path, "rb") as f:
        return b"libasan.so" in f.read()


def runtime_preload():
    return " ".join(subprocess.run(["gcc", f"-print-file-name={lib}"], capture_output=True, text=True).stdout.strip()
                    for lib in ("libasan.so", "libubsan.so"))
