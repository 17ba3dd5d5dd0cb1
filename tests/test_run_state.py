"""The resume state: one journal line per result, the snapshot rewritten only at start and end."""
import json

from autograder.state import RunState


def test_results_survive_a_crash_between_snapshots(tmp_path):
    state = RunState.resume(tmp_path, seed="s1")
    state.add("ana/01_frames", {"score": 3.0})
    state.add("bo/01_frames", {"score": 1.0})
    # no compact(): as if the grading process had been killed here
    again = RunState.read(tmp_path)
    assert again.seed == "s1"
    assert again.results == {"ana/01_frames": {"score": 3.0}, "bo/01_frames": {"score": 1.0}}


def test_adding_a_result_does_not_rewrite_the_snapshot(tmp_path):
    state = RunState.resume(tmp_path, seed="s1")
    snapshot = (tmp_path / "state.json").read_text()
    for i in range(50):
        state.add("s%d/01_frames" % i, {"score": float(i)})
    assert (tmp_path / "state.json").read_text() == snapshot
    assert len((tmp_path / "state.journal").read_text().splitlines()) == 50


def test_compact_folds_the_journal_into_the_snapshot(tmp_path):
    state = RunState.resume(tmp_path, seed="s1")
    state.add("ana/01_frames", {"score": 3.0})
    state.compact()
    assert not (tmp_path / "state.journal").exists()
    assert json.loads((tmp_path / "state.json").read_text())["results"] == {"ana/01_frames": {"score": 3.0}}


def test_a_line_cut_short_is_ignored_and_a_later_result_wins(tmp_path):
    state = RunState.resume(tmp_path, seed="s1")
    state.add("ana/01_frames", {"score": 0.0})
    state.add("ana/01_frames", {"score": 2.0})
    state.close()
    with open(tmp_path / "state.journal", "a") as f:
        f.write('{"seed": "s1", "key": "bo/01_fr')       # the crash came mid-line
    again = RunState.read(tmp_path)
    assert again.results == {"ana/01_frames": {"score": 2.0}}


def test_another_seed_or_fresh_starts_empty(tmp_path):
    state = RunState.resume(tmp_path, seed="s1")
    state.add("ana/01_frames", {"score": 3.0})
    state.close()
    assert RunState.resume(tmp_path, seed="s2").results == {}
    state = RunState.resume(tmp_path, seed="s2")
    state.add("ana/01_frames", {"score": 3.0})
    state.close()
    assert RunState.resume(tmp_path, fresh=True).results == {}
    # without a seed given, the run resumes with the recorded one
    state = RunState.resume(tmp_path, seed="s3")
    state.add("bo/01_frames", {"score": 1.0})
    state.close()
    resumed = RunState.resume(tmp_path)
    assert resumed.seed == "s3" and set(resumed.results) == {"bo/01_frames"}
