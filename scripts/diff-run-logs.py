#!/usr/bin/env python3
"""Compares two run logs (dtmpc run --out, dtmpc sim --dds --out) apart from wall-clock figures.

  scripts/diff-run-logs.py A.json B.json

Both logs are parsed (so the text layout does not matter: that is reported on its own line) and
the measured times are blanked: solver.{solve,setup,replan,derivative,function,linear_solver}_ms
of every replan record and summary.solve_ms. In the iterations budget mode
(--deterministic, solver.budget_mode=iterations) nothing else may differ between two runs of the
same build and scenario. Prints every differing value with its JSON pointer (at most 50) and
exits 1 when there is one.
"""
import json
import sys

TIMING = ("solve_ms", "setup_ms", "replan_ms", "derivative_ms", "function_ms", "linear_solver_ms")


def normalize(log):
    for step in log.get("steps", []):
        for key in TIMING:
            if key in step.get("solver", {}):
                step["solver"][key] = "<time>"
        step.pop("emitted_unix_ms", None)
    if "solve_ms" in log.get("summary", {}):
        log["summary"]["solve_ms"] = "<time>"
    return log


def diff(a, b, at, out):
    if type(a) is not type(b) and not (isinstance(a, (int, float)) and isinstance(b, (int, float))):
        out.append(f"{at or '/'}: {json.dumps(a)[:80]} != {json.dumps(b)[:80]}")
    elif isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{at}/{k}: only in {'B' if k not in a else 'A'}")
            else:
                diff(a[k], b[k], f"{at}/{k}", out)
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{at}: {len(a)} != {len(b)} entries")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{at}/{i}", out)
    elif a != b:
        out.append(f"{at or '/'}: {json.dumps(a)[:80]} != {json.dumps(b)[:80]}")


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    texts = [open(p).read() for p in argv[1:]]
    logs = [normalize(json.loads(t)) for t in texts]
    out = []
    diff(logs[0], logs[1], "", out)
    lines = [t.count("\n") for t in texts]
    layout = "the same" if lines[0] == lines[1] else "different"
    print(f"text layout: {layout} ({lines[0]} vs {lines[1]} lines)")
    for line in out[:50]:
        print(line)
    print(f"{len(out)} differing value(s) apart from the timing fields "
          f"({len(logs[0].get('steps', []))} vs {len(logs[1].get('steps', []))} replans)")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
