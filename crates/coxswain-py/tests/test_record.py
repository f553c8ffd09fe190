"""`coxswain.run(..., record=)` and `coxswain.compare(..., record=)`: the MCAP recording of a
300-s Case-1 run read back with the `mcap` package (its CDR decoded here, from the schema's
own field list): every column and message present, at the simulated times; bad recording
paths raise `ScenarioError` and write nothing."""

from __future__ import annotations

import json
import struct
from pathlib import Path
from typing import Any, Dict, List, Tuple

import numpy as np
import pytest
from mcap.reader import make_reader

import coxswain
from conftest import SCENARIOS


def read(path: Path) -> Tuple[Any, Dict[str, List[Tuple[Any, Any, Any]]]]:
    """The file's summary and its messages by topic, in the file's order."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics: Dict[str, List[Tuple[Any, Any, Any]]] = {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            topics.setdefault(channel.topic, []).append((schema, channel, message))
    return summary, topics


def fields(definition: bytes) -> List[str]:
    """The field names of a ros2msg definition of float64 fields (comments dropped)."""
    names = []
    for line in definition.decode().splitlines():
        line = line.split("#")[0].strip()
        if line:
            kind, name = line.split()
            assert kind == "float64", line
            names.append(name)
    return names


def ns(t: np.ndarray) -> List[int]:
    """Simulated time in nanoseconds, as the recording stamps it."""
    return [int(round(v * 1e9)) for v in t]


def test_a_300_s_case1_recording_holds_every_column_and_message(tmp_path: Path) -> None:
    path = tmp_path / "case1.mcap"
    result = coxswain.run(SCENARIOS / "case1.toml", record=path)
    assert result.status == "completed"
    # 300 s at h = 0.01 s: rows k = 0..=30000.
    rows = 30001
    assert result.rows == rows
    summary, topics = read(path)
    assert sorted(topics) == ["/hull", "/log", "/pose", "/reference", "/track"]

    log = topics["/log"]
    assert len(log) == rows
    schema, channel, _ = log[0]
    assert (schema.name, schema.encoding, channel.message_encoding) == (
        "coxswain_msgs/msg/Log", "ros2msg", "cdr")
    names = fields(schema.data)
    assert names == list(result.columns), "one field per logged column, in the CSV's order"
    # CDR: the 4-byte encapsulation header, then the float64 fields back to back.
    values = np.array([struct.unpack_from(f"<{len(names)}d", m.data, 4) for _, _, m in log])
    for i, name in enumerate(names):
        assert np.array_equal(values[:, i], result.columns[name]), name
    expected = ns(result.columns["t"])
    assert [m.log_time for _, _, m in log] == expected
    assert [m.publish_time for _, _, m in log] == expected
    assert [m.sequence for _, _, m in log] == list(range(rows))

    pose = topics["/pose"]
    assert pose[0][0].name == "foxglove_msgs/msg/FrameTransform"
    assert [m.log_time for _, _, m in pose] == expected
    # The last 7 float64: translation (east, north, 0) = (y, x, 0), then the quaternion.
    last = np.array([struct.unpack_from("<7d", m.data, len(m.data) - 56) for _, _, m in pose])
    assert np.array_equal(last[:, 0], result.columns["y"])
    assert np.array_equal(last[:, 1], result.columns["x"])
    half = 0.5 * (np.pi / 2 - result.columns["phi"])
    np.testing.assert_allclose(last[:, 5], np.sin(half), rtol=0, atol=1e-15)
    np.testing.assert_allclose(last[:, 6], np.cos(half), rtol=0, atol=1e-15)

    for topic in ("/hull", "/reference", "/track"):
        schema, channel, _ = topics[topic][0]
        assert (schema.name, schema.encoding, channel.message_encoding) == (
            "foxglove.SceneUpdate", "jsonschema", "json")
    assert [m.log_time for _, _, m in topics["/hull"]] == [0]
    assert [m.log_time for _, _, m in topics["/reference"]] == [0]
    # A track point every 10 rows (0.1 s): 3001 points; a segment every 10 points after the
    # first: 300 segments, one per simulated second, the n-th at n seconds.
    track = topics["/track"]
    assert [m.log_time for _, _, m in track] == [n * 10**9 for n in range(1, 301)]
    first = json.loads(track[0][2].data)["entities"][0]["lines"][0]["points"][0]
    assert (first["x"], first["y"]) == (result.columns["y"][0], result.columns["x"][0])

    counts = summary.statistics.channel_message_counts
    by_topic = {summary.channels[c].topic: n for c, n in counts.items()}
    assert by_topic == {"/log": rows, "/pose": rows, "/hull": 1, "/reference": 1, "/track": 300}


def short_case1(duration: float) -> str:
    return (SCENARIOS / "case1.toml").read_text().replace(
        "duration = 300.0", f"duration = {duration}")


def test_a_recorded_comparison_has_each_run_under_its_label(tmp_path: Path) -> None:
    path = tmp_path / "both.mcap"
    d = coxswain.compare(short_case1(5.0), ["ft-ordcl", "pid"], record=path)
    _, topics = read(path)
    for label in ("ft-ordcl", "pid"):
        run = d["runs"][label]
        log = topics[f"/{label}/log"]
        assert fields(log[0][0].data) == list(run.columns)
        assert [m.log_time for _, _, m in log] == ns(run.columns["t"])


def test_a_bad_recording_path_raises_and_writes_nothing(tmp_path: Path) -> None:
    text = short_case1(1.0)
    missing = tmp_path / "no-such-folder" / "r.mcap"
    with pytest.raises(coxswain.ScenarioError) as e:
        coxswain.run(text, record=missing)
    assert any("record" in p and "does not exist" in p for p in e.value.problems)
    assert not missing.parent.exists()

    existing = tmp_path / "old.mcap"
    existing.write_text("kept")
    for call in (lambda: coxswain.run(text, record=existing),
                 lambda: coxswain.compare(text, ["pid"], record=existing)):
        with pytest.raises(coxswain.ScenarioError) as e:
            call()
        assert any("exists" in p and "force=True" in p for p in e.value.problems)
        assert existing.read_text() == "kept"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.mcap"]

    coxswain.run(text, record=existing, force=True)
    _, topics = read(existing)
    # 1 s at 0.01 s: 101 rows.
    assert len(topics["/log"]) == 101
