#!/usr/bin/env python3
"""Table-driven test of fesctl's command-line grammar (Python standard library only).

Usage: cli_table_test.py FESCTL VERSION TABLE ROW   (run from the source root; ctest does that)
       cli_table_test.py FESCTL VERSION TABLE --group PREFIX [--strict]
                                                    every row whose name starts with PREFIX_,
                                                    all failures reported together

Each row of TABLE (cli_cases.txt) is `name | exit code | command | checks`:
  command  fesctl's arguments, split like a shell would (shlex); {tmp} is a fresh folder of
           the row; several commands are separated by ' ;; ', all but the last must exit 0;
           a setup command may also be
             @write PATH TEXT              write TEXT (\\n, \\t and \\xNN escapes) to PATH
             @edit SRC DST REGEX REPLACEMENT
                                           copy SRC to DST with REGEX replaced (re.sub, multi-line)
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
             absent=PATH             PATH does not exist or is empty (no result left behind)
Every command runs at most CASE_TIMEOUT_S seconds. With --strict (the hostile-input table):
a row expected to fail must leave stdout empty unless it checks out~ (nothing that looks like a
result), and a row expected to succeed may write no 'nan' or 'inf' into stdout or into any .csv
or .json file under {tmp}.
A failing row prints which check failed, the command, its exit code, stdout and stderr.
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

# the hostile table (--group): no command may run longer; the grammar table keeps 120 s
# for its sanitizer runs of whole identifications
CASE_TIMEOUT_S = 10
NON_FINITE = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)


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


def unescape(text):
    """\\n, \\t and \\xNN (bytes, read as UTF-8); every other backslash stays (\\1 in @edit)."""
    out = bytearray()
    i = 0
    while i < len(text):
        if text.startswith("\\n", i):
            out += b"\n"; i += 2
        elif text.startswith("\\t", i):
            out += b"\t"; i += 2
        elif re.match(r"\\x[0-9a-fA-F]{2}", text[i:i + 4]):
            out.append(int(text[i + 2:i + 4], 16)); i += 4
        else:
            out += text[i].encode("utf-8"); i += 1
    return out.decode("utf-8", "surrogateescape")


def run_setup(fesctl, setup):
    """Runs one setup command; returns an error text or None."""
    if setup and setup[0] == "@write":
        if len(setup) != 3:
            return f"@write needs PATH TEXT, got {setup}"
        with open(setup[1], "w", encoding="utf-8", errors="surrogateescape", newline="") as f:
            f.write(unescape(setup[2]))
        return None
    if setup and setup[0] == "@edit":
        if len(setup) != 5:
            return f"@edit needs SRC DST REGEX REPLACEMENT, got {setup}"
        with open(setup[1], encoding="utf-8") as f:
            text = f.read()
        edited, count = re.subn(setup[3], unescape(setup[4]), text, flags=re.MULTILINE)
        if count == 0:
            return f"@edit: /{setup[3]}/ does not occur in {setup[1]}"
        with open(setup[2], "w", encoding="utf-8") as f:
            f.write(edited)
        return None
    try:
        p = subprocess.run([fesctl] + setup, capture_output=True, text=True, timeout=CASE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return f"setup command ran longer than {CASE_TIMEOUT_S} s: fesctl {shlex.join(setup)}"
    if p.returncode != 0:
        return f"setup command exited {p.returncode}: fesctl {shlex.join(setup)}\n{p.stdout}{p.stderr}"
    return None


def run_row(fesctl, version, code, command, checks, tmp, strict=False):
    # "-" is the empty command line
    commands = [[] if c == "-" else shlex.split(c.replace("{tmp}", tmp)) for c in command.split(" ;; ")]
    for setup in commands[:-1]:
        error = run_setup(fesctl, setup)
        if error:
            return error
    args = commands[-1]
    stdout_to = None
    if args and args[0].startswith("STDOUT="):
        stdout_to = args.pop(0)[len("STDOUT="):]
    try:
        if stdout_to is None:
            p = subprocess.run([fesctl] + args, capture_output=True, text=True, timeout=CASE_TIMEOUT_S,
                               errors="replace")
        elif stdout_to == "closed":
            # the shell's `>&-`: fd 1 is not open in the child
            p = subprocess.run(["/bin/sh", "-c", 'exec "$@" >&-', "sh", fesctl] + args, stdout=None,
                               stderr=subprocess.PIPE, text=True, timeout=CASE_TIMEOUT_S, errors="replace")
            p.stdout = ""
        else:
            with open(stdout_to, "w") as target:
                p = subprocess.run([fesctl] + args, stdout=target, stderr=subprocess.PIPE, text=True,
                                   timeout=CASE_TIMEOUT_S, errors="replace")
            p.stdout = ""
    except subprocess.TimeoutExpired:
        return f"FAIL: ran longer than {CASE_TIMEOUT_S} s: fesctl {shlex.join(args)}"
    where = (f"command: fesctl {shlex.join(args)}\nexit code: {p.returncode}\n"
             f"--- stdout ---\n{p.stdout[:3000]}\n--- stderr ---\n{p.stderr[:3000]}")
    failures = []
    if p.returncode != code:
        failures.append(f"exit code {p.returncode}, expected {code}")
    doc = None
    for check in [c.strip() for c in checks.split(" ; ") if c.strip() and c.strip() != "-"]:
        kind, value = re.match(r"(out~|err~|json=|keys=|near=|null=|file=|absent=)(.*)", check).groups()
        if kind in ("out~", "err~"):
            text = p.stdout if kind == "out~" else p.stderr
            if not re.search(value, text, re.MULTILINE):
                failures.append(f"{'stdout' if kind == 'out~' else 'stderr'} does not match /{value}/")
        elif kind == "file=":
            path = value.replace("{tmp}", tmp)
            if not (os.path.isfile(path) and os.path.getsize(path) > 0):
                failures.append(f"file {path} missing or empty")
        elif kind == "absent=":
            path = value.replace("{tmp}", tmp)
            if os.path.isfile(path) and os.path.getsize(path) > 0:
                failures.append(f"file {path} was left behind")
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
    if strict and code != 0 and p.returncode != 0 and p.stdout.strip() and "out~" not in checks:
        failures.append("a refused command printed on stdout (it could be taken for a result)")
    if strict and code == 0 and p.returncode == 0:
        texts = [("stdout", p.stdout)]
        for root, _, names in os.walk(tmp):
            for name in names:
                if name.endswith((".csv", ".json")):
                    with open(os.path.join(root, name), encoding="utf-8", errors="replace") as f:
                        texts.append((name, f.read()))
        for where_, text in texts:
            m = NON_FINITE.search(text)
            if m:
                failures.append(f"{where_} holds a non-finite number {m.group(0)!r}")
    if failures:
        return "\n".join("FAIL: " + f for f in failures) + "\n" + where
    return None


def run_group(fesctl, version, table, prefix, strict):
    rows = read_rows(table)
    names = [n for n in rows if n.startswith(prefix + "_")]
    if not names:
        raise SystemExit(f"no row {prefix}_* in {table}")
    failed = []
    for name in names:
        code, command, checks = rows[name]
        with tempfile.TemporaryDirectory() as tmp:
            failure = run_row(os.path.abspath(fesctl), version, code, command, checks, tmp, strict)
        if failure:
            failed.append(name)
            print(f"row {name}:\n{failure}\n")
    print(f"{len(names) - len(failed)} of {len(names)} rows {prefix}_* pass" +
          (f"; failing: {', '.join(failed)}" if failed else ""))
    sys.exit(1 if failed else 0)


def main():
    if len(sys.argv) in (6, 7) and sys.argv[4] == "--group":
        fesctl, version, table, _, prefix = sys.argv[1:6]
        run_group(fesctl, version, table, prefix, sys.argv[6:] == ["--strict"])
    if len(sys.argv) != 5:
        raise SystemExit("usage: cli_table_test.py FESCTL VERSION TABLE ROW | --group PREFIX [--strict]")
    fesctl, version, table, row = sys.argv[1:]
    global CASE_TIMEOUT_S
    CASE_TIMEOUT_S = 120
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
