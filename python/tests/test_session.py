"""fesctl.run_session against `fesctl session isotonic-cadence --json` (same file, seed, simulated
devices): the same summary document, and it is what summary.json holds."""

import json
import warnings

import pytest

import fesctl

CONFIG = "examples/isotonic_cadence.toml"


def comparable(document, out):
    """The document with its output folder named "<out>" (the two runs write to different ones) and without
    "timing" (this machine's wall clock per tick, not a result)."""
    kept = {k: v for k, v in document.items() if k != "timing"}
    return json.loads(json.dumps(kept).replace(str(out), "<out>"))


def test_session_matches_the_command_line(cli, root, tmp_path):
    doc = cli("session", "isotonic-cadence", CONFIG, "--out", tmp_path / "cli", "--json", "--no-plots")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the session succeeds: no RuntimeWarning
        summary = fesctl.run_session("isotonic-cadence", str(root / CONFIG), str(tmp_path / "py"), plots=False)
    assert summary["session"] == "isotonic-cadence" and "timing" in summary
    assert summary == json.loads((tmp_path / "py" / "summary.json").read_text())
    assert comparable(summary, tmp_path / "py") == comparable(doc, tmp_path / "cli")


def test_unknown_session_and_bad_file(root, tmp_path):
    assert "isotonic-cadence" in fesctl.session_names()
    with pytest.raises(ValueError, match="unknown session 'cycling'"):
        fesctl.run_session("cycling", str(root / CONFIG), str(tmp_path))
    with pytest.raises(ValueError, match="missing.toml"):
        fesctl.run_session("isotonic-cadence", str(tmp_path / "missing.toml"), str(tmp_path / "out"))
