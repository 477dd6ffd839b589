"""The tables of the hostile-input suite.

    table(results)      one row per case: entry point, class, input, SQLITE_LIMIT_LENGTH, input
                        bytes, output bytes, seconds, peak MB above the baseline, time and
                        memory per (input + output) byte, outcome
    worst(results)      per entry point, the worst time and memory ratios and their cases, and
                        the largest share of its bound (bounds.py) a case takes
Result fields: case (cases.Case), bytes_in, bytes_out, seconds, excess (peak RSS bytes above
the baseline), outcome ("ok" or the error's first line), problem (None or what is wrong).
"""
import bounds


def per_byte(r):
    n = max(1, r.bytes_in + r.bytes_out)
    return r.seconds / n, r.excess / n


def name(r):
    return "%s%s" % (r.case.label, " [%s]" % r.case.limit if r.case.limit else "")


def table(results):
    print("%-30s %-8s %-44s %10s %10s %8s %8s %9s %9s  %s" % (
        "entry point", "class", "input [SQLITE_LIMIT_LENGTH]", "in bytes", "out bytes", "seconds", "peak MB",
        "us/byte", "B/byte", "outcome"))
    for r in sorted(results, key=lambda r: (r.case.entry, r.case.inp.cls, name(r))):
        t, m = per_byte(r)
        print("%-30s %-8s %-44s %10d %10d %8.3f %8.1f %9.4f %9.2f  %s" % (
            r.case.entry, r.case.inp.cls, name(r)[:44], r.bytes_in, r.bytes_out, r.seconds, r.excess / 1e6,
            t * 1e6, m, (r.problem or r.outcome)[:90]))


def worst(results):
    by_entry = {}
    for r in results:
        by_entry.setdefault(r.case.entry, []).append(r)
    print("%-30s %5s %9s %-44s %9s %-44s %6s %6s" % ("entry point", "cases", "us/byte", "worst time case", "B/byte",
                                                     "worst memory case", "time%", "mem%"))
    for entry in sorted(by_entry):
        rs = by_entry[entry]
        t = max(rs, key=lambda r: per_byte(r)[0])
        m = max(rs, key=lambda r: per_byte(r)[1])
        share_t = max((r.seconds / bounds.time_bound(r) for r in rs if r.case.inp.name not in bounds.TIME_TODO), default=0)
        share_m = max(r.excess / bounds.memory_bound(r) for r in rs)
        print("%-30s %5d %9.4f %-44s %9.2f %-44s %5.1f%% %5.1f%%" % (
            entry, len(rs), per_byte(t)[0] * 1e6, name(t)[:44], per_byte(m)[1], name(m)[:44], 100 * share_t,
            100 * share_m))
