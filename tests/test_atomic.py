"""Every written file appears whole or not at all, even when the writer is killed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest

from rnea_cli import atomic
from rnea_cli.atomic import atomic_open, write_atomic
from rnea_cli.errors import SpecError


def test_replaces_the_target_and_leaves_nothing_else(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    write_atomic(target, "new\n")
    assert target.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~atomic._umask())


@pytest.mark.parametrize("anonymous", [True, False], ids=["O_TMPFILE", "named temporary"])
def test_an_error_mid_write_keeps_the_old_file(tmp_path, monkeypatch, anonymous):
    if not anonymous:
        monkeypatch.delattr(os, "O_TMPFILE")
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError):
        with atomic_open(target) as handle:
            handle.write("half of the new")
            raise RuntimeError("the run failed")
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_copy_fallback_when_the_anonymous_file_cannot_be_linked(tmp_path, monkeypatch):
    class NoLink:
        def linkat(self, *args):
            return -1

    monkeypatch.setattr(atomic.ctypes, "CDLL", lambda *a, **k: NoLink())
    target = tmp_path / "out.bin"
    with atomic_open(target, "wb") as handle:
        handle.write(b"\x00\x01" * 100_000)
    assert target.read_bytes() == b"\x00\x01" * 100_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.bin"]


def test_unwritable_targets_are_clean_errors(tmp_path):
    with pytest.raises(SpecError) as caught:
        write_atomic(tmp_path / "no" / "such" / "dir.csv", "x")
    assert str(caught.value) == f"{tmp_path / 'no' / 'such' / 'dir.csv'}: cannot write: No such file or directory"
    with pytest.raises(SpecError, match="cannot write: is a directory"):
        write_atomic(tmp_path, "x")


WRITER = textwrap.dedent(
    """
    import sys, time
    from rnea_cli.atomic import atomic_open
    with atomic_open(sys.argv[1]) as out:
        out.write("new data\\n" * 10000)
        out.flush()
        print("writing", flush=True)
        time.sleep(60)
        out.write("the end\\n")
    """
)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT, signal.SIGTERM], ids=lambda s: s.name)
def test_killed_mid_write_leaves_the_old_file_and_no_temporary(tmp_path, sig):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    writer = subprocess.Popen([sys.executable, "-c", WRITER, str(target)], stdout=subprocess.PIPE, text=True)
    assert writer.stdout.readline() == "writing\n"
    writer.send_signal(sig)
    writer.wait(timeout=30)
    assert writer.returncode != 0
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]
