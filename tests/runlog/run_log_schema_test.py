#!/usr/bin/env python3
"""The run log's JSON Schema (docs/schema/run_log.schema.json) against what the commands write.

  run_log_schema_test.py run     DTMPC SCHEMA OUT_DIR LOG...   dtmpc run (the given logs, and a
                                                               dynamic-model run made here)
  run_log_schema_test.py sim-dds DTMPC SCHEMA OUT_DIR CONFIG.xml DOMAIN
                                                               dtmpc node + dtmpc sim --dds --out
  run_log_schema_test.py sse     DTMPC SCHEMA OUT_DIR          the data of dtmpc serve's replan and
                                                               edit events, and the log of the run
                                                               that was edited

Every check validates with scripts/validate-json.py (python3-jsonschema), then renames one field
of the checked output and expects the schema to refuse it: the schema names every field, so a
renamed field in the code fails here. Every child process is bounded (--run-for, --wait-for-node,
timeouts) and ended by its pid.
"""
import json
import os
import re
import signal
import subprocess
import sys
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATE = os.path.join(HERE, "..", "..", "scripts", "validate-json.py")
TIMEOUT_S = 600


def validate(schema, files, definition=None, lines=False, expect_ok=True):
    cmd = [sys.executable, VALIDATE, schema]
    if definition:
        cmd += ["--def", definition]
    if lines:
        cmd.append("--lines")
    r = subprocess.run(cmd + files, capture_output=True, text=True, timeout=TIMEOUT_S)
    out = (r.stdout + r.stderr).strip()
    if expect_ok and r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(files)} does not match the schema:\n{out[-4000:]}")
    if not expect_ok and r.returncode != 1:
        sys.exit(f"FAIL: the schema accepted a renamed field ({' '.join(files)}):\n{out[-2000:]}")
    print(out.splitlines()[-1])


def rename_one(value, out_path, lines=False):
    """Writes `value` with one key of its first replan record renamed (verdict.ok -> verdict.okay,
    the way a code change would) to out_path."""
    record = value["steps"][0] if "steps" in value else value
    record["verdict"]["okay"] = record["verdict"].pop("ok")
    with open(out_path, "w") as f:
        f.write(json.dumps(value) + ("\n" if lines else ""))


def check_log(schema, path, out_dir):
    validate(schema, [path])
    with open(path) as f:
        log = json.load(f)
    if not log["steps"]:
        sys.exit(f"FAIL: {path} has no replan record")
    renamed = os.path.join(out_dir, "renamed_" + os.path.basename(path))
    rename_one(log, renamed)
    validate(schema, [renamed], expect_ok=False)


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S, **kw)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}:\n{(r.stdout + r.stderr)[-4000:]}")
    return r


def mode_run(exe, schema, out_dir, logs):
    for log in logs:
        check_log(schema, log, out_dir)
    # The dynamic model adds v_y and r to the ego states.
    path = os.path.join(out_dir, "schema_run_dynamic.json")
    run([exe, "run", "t_intersection_rule_violation", "--deterministic", "--quiet",
         "--set", "loop.duration_s=0.6", "--set", 'loop.planner_model="dynamic"', "--out", path])
    check_log(schema, path, out_dir)


def post(url, body):
    req = urllib.request.Request(url, data=body, method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.load(r)


def stop(p):
    if p.poll() is None:
        os.kill(p.pid, signal.SIGTERM)
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.kill(p.pid, signal.SIGKILL)
            p.wait()


def mode_sim_dds(exe, schema, out_dir, config, domain):
    env = dict(os.environ)
    env["CYCLONEDDS_URI"] = (f"file://{config},<CycloneDDS><Domain id=\"any\"><Discovery>"
                             f"<Tag>dtmpc-test-{os.getpid()}</Tag></Discovery></Domain></CycloneDDS>")
    common = ["phantom_cleared", "--domain", str(domain), "--set", "loop.duration_s=0.6",
              "--set", 'solver.budget_mode="iterations"']
    path = os.path.join(out_dir, "schema_sim_dds.json")
    with open(os.path.join(out_dir, "schema_node.log"), "w") as node_log:
        node = subprocess.Popen([exe, "node", *common, "--run-for", str(TIMEOUT_S), "--quiet"],
                                stdout=node_log, stderr=subprocess.STDOUT, env=env)
        try:
            run([exe, "sim", "--dds", *common, "--wait-for-node", "120", "--quiet", "--out", path],
                env=env)
        finally:
            stop(node)
    check_log(schema, path, out_dir)
    # One layout with dtmpc run --out (run_log_text): each replan record on a line of its own.
    with open(path) as f:
        text = f.read()
    steps = json.loads(text)["steps"]
    lines = [l for l in text.splitlines() if l.startswith('  {"accepted":')]
    if len(lines) != len(steps):
        sys.exit(f"FAIL: {path} is not in dtmpc run's layout: {len(lines)} record lines for "
                 f"{len(steps)} replans")


def mode_sse(exe, schema, out_dir):
    web = os.path.join(out_dir, "schema_web")
    os.makedirs(web, exist_ok=True)
    with open(os.path.join(web, "index.html"), "w") as f:
        f.write("<!doctype html><title>dtmpc</title>\n")
    serve = subprocess.Popen([exe, "serve", "--port", "0", "--no-autostart", "--web-dir", web,
                              "--run-for", str(TIMEOUT_S), "--scenario-dir",
                              os.path.join(out_dir, "schema_scenarios")],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        port = None
        for line in serve.stdout:
            m = re.search(r"http://[^:]+:(\d+)/", line)
            if m:
                port = int(m.group(1))
                break
        if port is None:
            sys.exit("FAIL: dtmpc serve printed no address")
        base = f"http://127.0.0.1:{port}"
        events = urllib.request.urlopen(base + "/api/events", timeout=TIMEOUT_S)
        # At real time, so that the edit posted after the first replan applies before the end.
        body = json.dumps({"scenario": "phantom_cleared", "realtime_factor": 1,
                           "overrides": {"loop.duration_s": 2.0,
                                         "solver.budget_mode": "iterations"}}).encode()
        run_id = post(base + "/api/runs", body)["run_id"]
        data, edits, event = [], [], None
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            line = events.readline().decode()
            if not line:
                break
            line = line.rstrip("\n")
            if line.startswith("event:"):
                event = line[6:].strip()
            elif line.startswith("data:") and event == "replan":
                record = json.loads(line[5:])
                if record.get("run_id") == run_id:
                    data.append(line[5:].strip())
                    if len(data) == 1:  # an edit from the current instant
                        patch = [{"op": "replace", "path": "/agents/0/existence_probability",
                                  "value": 0.5}]
                        post(f"{base}/api/runs/{run_id}/edit", json.dumps({"patch": patch}).encode())
            elif line.startswith("data:") and event == "edit":
                record = json.loads(line[5:])
                if record.get("run_id") == run_id:
                    edits.append(line[5:].strip())
            elif line.startswith("data:") and event == "run_state":
                state = json.loads(line[5:])
                if state.get("run_id") == run_id and state.get("state") not in ("running", "paused"):
                    break  # the run has ended: every replan event of it has been sent
            elif not line:
                event = None
        if not data:
            sys.exit("FAIL: no replan event of the run arrived")
        if not edits:
            sys.exit("FAIL: no edit event of the run arrived")
        log_path = os.path.join(out_dir, "schema_sse_edited_run.json")
        with urllib.request.urlopen(f"{base}/api/runs/{run_id}/log", timeout=60) as r:
            with open(log_path, "wb") as f:
                f.write(r.read())
    finally:
        stop(serve)
    check_log(schema, log_path, out_dir)
    with open(log_path) as f:
        if len(json.load(f)["edits"]) != len(edits):
            sys.exit(f"FAIL: {log_path} does not record the {len(edits)} edit(s) of the run")
    path = os.path.join(out_dir, "schema_sse_edit.jsonl")
    with open(path, "w") as f:
        f.write("\n".join(edits) + "\n")
    validate(schema, [path], definition="edit_event", lines=True)
    renamed = os.path.join(out_dir, "renamed_schema_sse_edit.jsonl")
    edit = json.loads(edits[0])
    edit["before"] = edit.pop("before_replan")
    with open(renamed, "w") as f:
        f.write(json.dumps(edit) + "\n")
    validate(schema, [renamed], definition="edit_event", lines=True, expect_ok=False)
    path = os.path.join(out_dir, "schema_sse_replan.jsonl")
    with open(path, "w") as f:
        f.write("\n".join(data) + "\n")
    validate(schema, [path], definition="replan_event", lines=True)
    renamed = os.path.join(out_dir, "renamed_schema_sse_replan.jsonl")
    rename_one(json.loads(data[0]), renamed, lines=True)
    validate(schema, [renamed], definition="replan_event", lines=True, expect_ok=False)


def main(argv):
    mode, exe, schema, out_dir, *rest = argv
    os.makedirs(out_dir, exist_ok=True)
    if mode == "run":
        mode_run(exe, schema, out_dir, rest)
    elif mode == "sim-dds":
        mode_sim_dds(exe, schema, out_dir, rest[0], int(rest[1]))
    elif mode == "sse":
        mode_sse(exe, schema, out_dir)
    else:
        sys.exit(f"unknown mode {mode}")
    print("run_log_schema_test: passed")


if __name__ == "__main__":
    main(sys.argv[1:])
