#!/usr/bin/env python3
"""Table-driven test of fesctl's command-line grammar (Python standard library only).

Usage: cli_table_test.py FESCTL VERSION TABLE ROW   (run from the source root; ctest does that)

Each row of TABLE (cli_cases.txt) is `name | exit code | command | checks`:
  command  fesctl's arguments, split like a shell would (shlex); {tmp} is a fresh folder of
           the row; several commands are separated by ' ;; ', all but the last must exit 0;
           the last one may start with STDOUT=PATH (its standard output goes to PATH, e.g.
           /dev/full) or STDOUT=closed (it runs with standard output closed)
  checks   separated by ' ; ':
             out~REGEX / err~REGEX   stdout / stderr matches (re.search, multi-line)
             json=COMMAND            stdout is one JSON object whose fesctl_version is VERSION
                                     and whose command is COMMAND
             keys=a,b.c              these keys exist in that object (b.c: key c inside b)
             near=KEY:VALUE:TOL      |object[KEY] - VALUE| <= TOL
             null=KEY                object[KEY] is null
             file=PATH               PATH exists and is not empty
A failing row prints which check failed, the command, its exit code, stdout and stderr.
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile


def read_rows(path):
    rows = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            fields = [x.strip() for x in line.split(" | ")]
            if len(fields) != 4:
                raise SystemExit(f"{path}:{number}: expected 'name | exit | command | checks', got {line!r}")
            name, code, command, checks = fields
            if name in rows:
                raise SystemExit(f"{path}:{number}: row {name!r} appears twice")
            rows[name] = (int(code), command, checks)
    return rows


def lookup(doc, key):
    for part in key.split("."):
        if not isinstance(doc, dict) or part not in doc:
            raise KeyError(key)
        doc = doc[part]
    return doc


def run_row(fesctl, version, code, command, checks, tmp):
    # "-" is the empty command line
    commands = [[] if c == "-" else shlex.split(c.replace("{tmp}", tmp)) for c in command.split(" ;; ")]
    for setup in commands[:-1]:
        p = subprocess.run([fesctl] + setup, capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            return f"setup command exited {p.returncode}: fesctl {shlex.join(setup)}\n{p.stdout}{p.stderr}"
    args = commands[-1]
    stdout_to = None
    if args and args[0].startswith("STDOUT="):
        stdout_to = args.pop(0)[len("STDOUT="):]
    if stdout_to is None:
        p = subprocess.run([fesctl] + args, capture_output=True, text=True, timeout=120)
    elif stdout_to == "closed":
        # the shell's `>&-`: fd 1 is not open in the child
        p = subprocess.run(["/bin/sh", "-c", 'exec "$@" >&-', "sh", fesctl] + args, stdout=None,
                           stderr=subprocess.PIPE, text=True, timeout=120)
        p.stdout = ""
    else:
        with open(stdout_to, "w") as target:
            p = subprocess.run([fesctl] + args, stdout=target, stderr=subprocess.PIPE, text=True, timeout=120)
        p.stdout = ""
    where = (f"command: fesctl {shlex.join(args)}\nexit code: {p.returncode}\n"
             f"--- stdout ---\n{p.stdout[:3000]}\n--- stderr ---\n{p.stderr[:3000]}")
    failures = []
    if p.returncode != code:
        failures.append(f"exit code {p.returncode}, expected {code}")
    doc = None
    for check in [c.strip() for c in checks.split(" ; ") if c.strip() and c.strip() != "-"]:
        kind, value = re.match(r"(out~|err~|json=|keys=|near=|null=|file=)(.*)", check).groups()
        if kind in ("out~", "err~"):
            text = p.stdout if kind == "out~" else p.stderr
            if not re.search(value, text, re.MULTILINE):
                failures.append(f"{'stdout' if kind == 'out~' else 'stderr'} does not match /{value}/")
        elif kind == "file=":
            path = value.replace("{tmp}", tmp)
            if not (os.path.isfile(path) and os.path.getsize(path) > 0):
                failures.append(f"file {path} missing or empty")
        elif kind == "json=":
            try:
                doc = json.loads(p.stdout)
            except json.JSONDecodeError as e:
                failures.append(f"stdout is not JSON: {e}")
                break
            if not isinstance(doc, dict):
                failures.append(f"the JSON document is a {type(doc).__name__}, not an object")
                break
            if doc.get("fesctl_version") != version:
                failures.append(f"fesctl_version = {doc.get('fesctl_version')!r}, expected {version!r}")
            if doc.get("command") != value:
                failures.append(f"command = {doc.get('command')!r}, expected {value!r}")
        elif doc is None:
            failures.append(f"{check}: needs a json= check before it")
        elif kind == "keys=":
            for key in value.split(","):
                try:
                    lookup(doc, key)
                except KeyError:
                    failures.append(f"JSON key {key} missing")
        elif kind == "near=":
            key, expected, tol = value.rsplit(":", 2)
            try:
                got = lookup(doc, key)
            except KeyError:
                failures.append(f"JSON key {key} missing")
                continue
            if not isinstance(got, (int, float)) or abs(got - float(expected)) > float(tol):
                failures.append(f"{key} = {got}, expected {expected} +- {tol}")
        elif kind == "null=":
            try:
                if lookup(doc, value) is not None:
                    failures.append(f"{value} = {lookup(doc, value)}, expected null")
            except KeyError:
                failures.append(f"JSON key {value} missing")
    if failures:
        return "\n".join("FAIL: " + f for f in failures) + "\n" + where
    return None


def main():
    if len(sys.argv) != 5:
        raise SystemExit("usage: cli_table_test.py FESCTL VERSION TABLE ROW")
    fesctl, version, table, row = sys.argv[1:]
    rows = read_rows(table)
    if row not in rows:
        raise SystemExit(f"no row {row!r} in {table}")
    code, command, checks = rows[row]
    with tempfile.TemporaryDirectory() as tmp:
        failure = run_row(os.path.abspath(fesctl), version, code, command, checks, tmp)
    if failure:
        print(f"row {row}:\n{failure}")
        sys.exit(1)
    print(f"ok: row {row}: fesctl {command}")


if __name__ == "__main__":
    main()
