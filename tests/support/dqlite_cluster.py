"""`motion node` clusters for the tests, on 127.0.0.1 only (docs/cluster.md).

    cluster = Cluster(motion, tmp, 3)    # nodes 1..3 on free ports, node 1 founded it
    cluster.spec() -> "127.0.0.1:P1,127.0.0.1:P2,127.0.0.1:P3" (for --cluster)
    cluster.leader() -> node id or None; cluster.kill(i, signal.SIGKILL); cluster.start(i)
    cluster.dump(i) -> (database bytes, WAL bytes) as node i holds them (dqlite's DUMP)
    cluster.stop_all()

Every node dies with this process (PR_SET_PDEATHSIG), however it ends, and each has its
own data directory under tmp. The little wire protocol here (LEADER, DUMP) follows
dqlite's documented format: an 8-byte header (words, type), little-endian words.
"""
import ctypes
import os
import signal
import socket
import struct
import subprocess
import time

DATABASE = "library"


def _die_with_parent():
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _text(body, pos):
    end = body.index(b"\0", pos)
    return body[pos:end].decode(), (end + 1 + 7) // 8 * 8


def request(address, rtype, body, timeout=10):
    """Sends one request (handshake first) to `address`; (response type, body)."""
    host, port = address.rsplit(":", 1)
    with socket.create_connection((host, int(port)), timeout=timeout) as s:
        s.sendall(struct.pack("<Q", 1) + struct.pack("<IBBH", len(body) // 8, rtype, 0, 0) + body)
        head = _recv(s, 8)
        words, got, _, _ = struct.unpack("<IBBH", head)
        return got, _recv(s, words * 8)


def _recv(s, n):
    out = b""
    while len(out) < n:
        chunk = s.recv(n - len(out))
        if not chunk:
            raise ConnectionError("the node closed the connection")
        out += chunk
    return out


def _padded_text(t):
    b = t.encode() + b"\0"
    return b + b"\0" * (-len(b) % 8)


class Cluster:
    def __init__(self, motion, tmp, n, start=True):
        self.motion, self.tmp = motion, tmp
        self.ports = {i: free_port() for i in range(1, n + 1)}
        self.procs = {}
        if start:
            for i in range(1, n + 1):
                self.start(i)
            self.wait_for_leader()

    def address(self, i):
        return f"127.0.0.1:{self.ports[i]}"

    def spec(self, nodes=None):
        return ",".join(self.address(i) for i in (nodes or sorted(self.ports)))

    def node_args(self, i, join=True):
        args = [self.motion, "node", "--id", str(i), "--address", self.address(i),
                "--data", os.path.join(self.tmp, f"node{i}")]
        others = [j for j in sorted(self.ports) if j != i and j in self.procs]
        if join and i != 1 and others:
            args += ["--join", self.spec(others)]
        return args

    def start(self, i, timeout=60):
        """Starts node i (joining the running ones); waits for its "running" line."""
        p = subprocess.Popen(self.node_args(i), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             preexec_fn=_die_with_parent)
        self.procs[i] = p
        deadline = time.time() + timeout
        line = ""
        while time.time() < deadline:
            line = p.stdout.readline()
            if "running" in line or p.poll() is not None:
                break
        if "running" not in line:
            p.kill()
            raise RuntimeError(f"node {i} did not start: {line!r} {p.stderr.read() if p.poll() is not None else ''}")
        return p

    def kill(self, i, sig=signal.SIGKILL):
        p = self.procs.pop(i)
        p.send_signal(sig)
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        return p

    def stop_all(self):
        for i in list(self.procs):
            self.kill(i)

    def leader_as_seen_by(self, i):
        got, body = request(self.address(i), 0, struct.pack("<Q", 0), timeout=5)
        if got != 1:
            return None
        node_id = struct.unpack_from("<Q", body)[0]
        address, _ = _text(body, 8)
        return node_id if address else None

    def leader(self):
        for i in sorted(self.procs):
            try:
                lead = self.leader_as_seen_by(i)
            except OSError:
                continue
            if lead in self.procs:
                return lead
        return None

    def wait_for_leader(self, timeout=30, other_than=None):
        deadline = time.time() + timeout
        while time.time() < deadline:
            lead = self.leader()
            if lead is not None and lead != other_than:
                return lead
            time.sleep(0.05)
        raise RuntimeError(f"no leader within {timeout} s")

    def dump(self, i):
        """The library database and its WAL as node i holds them."""
        got, body = request(self.address(i), 15, _padded_text(DATABASE), timeout=60)
        if got != 9:
            code = struct.unpack_from("<Q", body)[0] if got == 0 else None
            raise RuntimeError(f"node {i}: DUMP answered type {got} (code {code})")
        n = struct.unpack_from("<Q", body)[0]
        pos, files = 8, []
        for _ in range(n):
            _, pos = _text(body, pos)
            size = struct.unpack_from("<Q", body, pos)[0]
            pos += 8
            files.append(body[pos:pos + size])
            pos += (size + 7) // 8 * 8
        return files[0], files[1]

    def write_copy(self, i, folder):
        """Node i's database written as an ordinary SQLite file (with its WAL); its path."""
        db, wal = self.dump(i)
        os.makedirs(folder, exist_ok=True)
        path = os.path.join(folder, f"node{i}.db")
        for old in (path, path + "-wal", path + "-shm"):  # a stale -shm would misread the new WAL
            if os.path.exists(old):
                os.remove(old)
        with open(path, "wb") as f:
            f.write(db)
        with open(path + "-wal", "wb") as f:
            f.write(wal)
        return path


class Connection:
    """One open connection to node `address` with database `name` open: exec and query with
    text or integer parameters, the answer's body undecoded (for timing and probes)."""

    def __init__(self, address, name=DATABASE, timeout=10):
        host, port = address.rsplit(":", 1)
        self.s = socket.create_connection((host, int(port)), timeout=timeout)
        self.s.sendall(struct.pack("<Q", 1))
        got, _ = self._call(3, _padded_text(name) + struct.pack("<Q", 0) + _padded_text("volatile"))
        if got != 4:
            raise RuntimeError(f"{address}: OPEN answered type {got}")

    def _call(self, rtype, body):
        self.s.sendall(struct.pack("<IBBH", len(body) // 8, rtype, 0, 0) + body)
        words, got, _, _ = struct.unpack("<IBBH", _recv(self.s, 8))
        return got, _recv(self.s, words * 8)

    @staticmethod
    def _params(values):
        head = bytes([len(values)] + [1 if isinstance(v, int) else 3 for v in values])
        body = head + b"\0" * (-len(head) % 8)
        for v in values:
            body += struct.pack("<q", v) if isinstance(v, int) else _padded_text(v)
        return body

    def exec(self, sql, *values):
        """True when the statement ran (RESULT), False on a FAILURE answer."""
        got, _ = self._call(8, struct.pack("<Q", 0) + _padded_text(sql) + self._params(values))
        return got == 6

    def query(self, sql, *values):
        """The ROWS answer's body (raises on a FAILURE)."""
        got, body = self._call(9, struct.pack("<Q", 0) + _padded_text(sql) + self._params(values))
        if got != 7:
            raise RuntimeError(f"QUERY answered type {got}")
        return body

    def close(self):
        self.s.close()
