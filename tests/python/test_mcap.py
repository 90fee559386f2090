"""The CLI's MCAP files open with the `mcap` Python reader and hold the channels (issue: the simultaneous
simulation, acceptance 1): CDR messages of `ros2msg` schemas (issue 18), decoded here by an independent
reader, `mcap-ros2-support`'s decoder (installed by tests/all.sh), in zstd chunks, with the `ashev`
metadata record (issue 17, item 7)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

mcap_reader = pytest.importorskip("mcap.reader", reason="the `mcap` package is installed by tests/all.sh")
ros2_decoder = pytest.importorskip(
    "mcap_ros2.decoder", reason="the `mcap-ros2-support` package is installed by tests/all.sh"
)

VARIANTS = ["conventional_passive", "conventional_active", "hev_passive", "hev_active"]


@pytest.mark.parametrize("variant", VARIANTS)
def test_bumpy_ece_writes_its_files_and_the_mcap_holds_the_channels(cli_out: Path, variant: str) -> None:
    d = cli_out / "bumpy_ece" / variant
    assert sorted(p.name for p in d.iterdir()) == [
        "channels.csv",
        "channels.mcap",
        "provenance.json",
        "scenario.yaml",
        "summary.json",
    ]
    with open(d / "channels.csv", newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        n_rows = sum(1 for _ in rows)
    # Every CSV column names its unit in its suffix (or is dimensionless by name).
    dimensionless = {"gear", "engine_on", "soc"}
    units = ("_s", "_m", "_w", "_n", "_s2", "_rad", "_n_m", "_g_per_s", "_c", "_v", "_a")
    for name in header:
        assert name in dimensionless or name.endswith(units), name
    assert header[0] == "time_s"

    with open(d / "channels.csv", newline="") as f:
        csv_rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:]]

    with open(d / "channels.mcap", "rb") as f:
        reader = mcap_reader.make_reader(f, decoder_factories=[ros2_decoder.DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None
        topics = {c.topic: c for c in summary.channels.values()}
        assert set(topics) == {"/vehicle", "/ride", "/powertrain"}
        for c in topics.values():
            assert c.message_encoding == "cdr"
            assert summary.schemas[c.schema_id].encoding == "ros2msg"
        assert summary.chunk_indexes and all(ci.compression == "zstd" for ci in summary.chunk_indexes)
        counts = summary.statistics.channel_message_counts
        assert all(counts[c.id] == n_rows for c in topics.values())
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        assert metadata["ashev"]["version"]
        # The run's scenario: its name, and the variant's layered spec as YAML (the HEV variants' own
        # powertrain).
        assert metadata["scenario"]["name"] == "bumpy_ece"
        spec_text = metadata["scenario"]["text"]
        assert ("\npowertrain:\n  parallel_hev:" in spec_text) == variant.startswith("hev")
        assert ("\npowertrain:\n  conventional:" in spec_text) == variant.startswith("conventional")
        fields: set[str] = set()
        last_t = -1
        for i, (_, channel, message, decoded) in enumerate(
            reader.iter_decoded_messages(topics=["/ride", "/powertrain"], log_time_order=False)
        ):
            names = decoded.__slots__
            fields.update(names)
            if channel.topic == "/ride":
                assert message.log_time >= last_t
                last_t = message.log_time
            # The decoded values are the CSV's, exactly (both the same f64: CSV in shortest round-trip
            # digits), at the row of the message's time.
            if i < 200:
                row = csv_rows[round(decoded.time_s / (csv_rows[1][0] - csv_rows[0][0]))]
                assert row[0] == decoded.time_s
                for name in names:
                    assert getattr(decoded, name) == row[header.index(name)], name
    # The MCAP holds every channel of the CSV.
    assert set(header) - {"speed_m_per_s", "distance_m"} <= fields
    for needed in ["bounce_acc_m_per_s2", "as_supply_power_w", "engine_torque_demand_n_m", "fuel_g_per_s"]:
        assert needed in fields, needed
    if variant.startswith("hev"):
        assert "soc" in fields and "bus_power_w" in fields
