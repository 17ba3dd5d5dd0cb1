"""The resume state of a grading run: ``state.json`` (a snapshot) and ``state.journal`` (appended).

A run records every result as it completes, so an interrupted run resumes where it stopped.
Rewriting the whole snapshot after each result made the main process's work per result grow
with the class (0.3 s per result at 5,000 results): the main process is the one serial part
of a run, so that cost capped the speed-up on many cores.  Instead each result is one line
appended to the journal, and the snapshot is rewritten only when a run starts and ends
(:meth:`RunState.compact`).  Reading replays the journal over the snapshot; a last line cut
short by a crash is ignored (that result is graded again, which is idempotent).
"""
from __future__ import annotations

import json
import os
import pathlib
import secrets

VERSION = 1


class RunState:
    """The seed and every result recorded so far, keyed ``student/chapter``."""

    def __init__(self, folder: pathlib.Path, seed: str, results: dict | None = None):
        self.path = pathlib.Path(folder) / "state.json"
        self.journal_path = self.path.with_suffix(".journal")
        self.seed = seed
        self.results = dict(results or {})
        self._journal = None

    @classmethod
    def resume(cls, folder: pathlib.Path, fresh: bool = False, seed: str | None = None) -> RunState:
        """The previous run's state (same seed) when there is one, else a new one; written at once."""
        previous = None if fresh else cls.read(folder)
        seed = seed or (previous.seed if previous else None) or secrets.token_hex(16)
        state = previous if previous is not None and previous.seed == seed else cls(folder, seed)
        state.compact()
        return state

    @classmethod
    def read(cls, folder: pathlib.Path) -> RunState | None:
        """The state in ``folder`` (snapshot plus journal), or None when there is none of this version."""
        path = pathlib.Path(folder) / "state.json"
        try:
            snap = json.loads(path.read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(snap, dict) or snap.get("version") != VERSION or not snap.get("seed"):
            return None
        state = cls(folder, snap["seed"], snap.get("results") or {})
        state._replay()
        return state

    def _replay(self) -> None:
        try:
            lines = self.journal_path.read_text().splitlines()
        except OSError:
            return
        for line in lines:
            try:
                entry = json.loads(line)
            except ValueError:
                continue   # a line cut short by a crash
            if isinstance(entry, dict) and entry.get("seed") == self.seed and "key" in entry:
                self.results[entry["key"]] = entry["result"]

    def add(self, key: str, result: dict) -> None:
        """Record one result: one line appended to the journal (flushed, so a crash keeps it)."""
        self.results[key] = result
        if self._journal is None:
            self._journal = open(self.journal_path, "a", encoding="utf-8")
        self._journal.write(json.dumps({"seed": self.seed, "key": key, "result": result}, default=str) + "\n")
        self._journal.flush()

    def compact(self) -> None:
        """Write the snapshot with every result, then drop the journal it now contains."""
        self.close()
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps({"version": VERSION, "seed": self.seed, "results": self.results}, default=str))
        os.replace(tmp, self.path)
        try:
            self.journal_path.unlink()
        except FileNotFoundError:
            pass

    def close(self) -> None:
        if self._journal is not None:
            self._journal.close()
            self._journal = None
