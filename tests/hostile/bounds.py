"""The bounds the hostile-input suite asserts (docs/reliability.md, "The hostile-input suite").

For every case, with n = input bytes + output bytes:
    seconds                    <= TIME_PER_BYTE x n + TIME_CONSTANT
    peak RSS above the baseline <= MEMORY_PER_BYTE x n + MEMORY_CONSTANT
Measured on 2 shared cores, the slowest case takes under a tenth of its time bound (CI
machines vary) and the largest under half of its memory bound. The constants cover the
start of a process and the values one small chunk may claim (65536 + 728 x its size,
docs/format.md section 4).

    time_bound(r), memory_bound(r)   the bounds of a case (seconds, bytes)
    problems(r) -> [str]    what is over the bounds
    todo(r) -> str or None  a known excess whose assertion is off (printed as TODO)
    note(r) -> str or None  something else worth a line (printed as NOTE)
"""

TIME_PER_BYTE = 5e-3
TIME_CONSTANT = 2.0
MEMORY_PER_BYTE = 32 << 10
MEMORY_CONSTANT = 8 << 20

# IKBP at 32 tips, claiming the most frames its bytes allow: the inverse kinematics cost per
# value ((3T)^2 / 2 operations at T = 32) times 728 values per byte. Within the documented
# rule, but a fifth to a half of the time bound, not a tenth: its time is reported, not asserted.
TIME_TODO = {"claim_most_frames-wide32-ikbp-step"}


def time_bound(r):
    return TIME_PER_BYTE * (r.bytes_in + r.bytes_out) + TIME_CONSTANT


def memory_bound(r):
    return MEMORY_PER_BYTE * (r.bytes_in + r.bytes_out) + MEMORY_CONSTANT


def problems(r):
    out = []
    if r.seconds > time_bound(r) and r.case.inp.name not in TIME_TODO:
        out.append("time %.2f s over the bound %.2f s" % (r.seconds, time_bound(r)))
    if r.excess > memory_bound(r):
        out.append("memory %.1f MB over the bound %.1f MB" % (r.excess / 1e6, memory_bound(r) / 1e6))
    return out


def todo(r):
    """For the cases of TIME_TODO that take longer than TIME_CONSTANT."""
    if r.case.inp.name not in TIME_TODO or r.seconds <= TIME_CONSTANT:
        return None
    n = r.bytes_in + r.bytes_out
    return ("%.2f s for %d bytes (%.2f ms per byte, bound %.2f ms): IKBP's inverse kinematics at 32 tips x 728 "
            "values per byte; charge the IK work against the chunk's value budget, or lower the tip cap" % (
                r.seconds, n, r.seconds / n * 1e3, TIME_PER_BYTE * 1e3))


def note(r):
    if r.case.entry == "motion encode" and "bytes can hold" in r.outcome:
        return "the encoder wrote a stream that its own index rule (docs/format.md section 4) refuses: " + r.outcome
    return None
