"""`motion serve` for the tests: started on a free port, stopped at the end.

    server = MotionServer(motion, db[, option...]); server.get("/api/clips") -> (status, headers, body)
    server.raw(bytes) -> (status or None, answer bytes); server.stop()
"""
import ctypes
import signal
import socket
import subprocess
import urllib.error
import urllib.request


def _die_with_parent():
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


class MotionServer:
    def __init__(self, motion, db, *options):
        # The server gets SIGTERM when this process dies (PR_SET_PDEATHSIG), however it dies:
        # an orphaned server would hold the test's output pipes open and stall ctest.
        self.p = subprocess.Popen([motion, "serve", db, "--port", "0", *options], stdout=subprocess.PIPE, text=True,
                                  preexec_fn=_die_with_parent)
        self.first_line = self.p.stdout.readline().strip()
        prefix = "motion serve: http://127.0.0.1:"
        if not self.first_line.startswith(prefix):
            self.p.kill()
            raise RuntimeError(f"motion serve did not start: {self.first_line!r}")
        self.port = int(self.first_line[len(prefix):].strip("/"))
        self.url = f"http://127.0.0.1:{self.port}"

    def get(self, path):
        try:
            with urllib.request.urlopen(self.url + path, timeout=60) as r:
                return r.status, dict(r.headers), r.read()
        except urllib.error.HTTPError as e:
            return e.code, dict(e.headers), e.read()

    def raw(self, data, half_close=False):
        """Sends raw bytes (then, with half_close, ends the sending side) and reads until the
        server closes; the status of the answer, or None when it closed without one."""
        with socket.create_connection(("127.0.0.1", self.port), timeout=30) as s:
            s.sendall(data)
            if half_close:
                try:
                    s.shutdown(socket.SHUT_WR)
                except OSError:
                    pass
            got = b""
            while True:
                try:
                    chunk = s.recv(65536)
                except (ConnectionResetError, socket.timeout):
                    break
                if not chunk:
                    break
                got += chunk
        if not got.startswith(b"HTTP/1.1 "):
            return None, got
        return int(got[9:12]), got

    def stop(self):
        self.p.terminate()
        self.p.wait(timeout=30)
