"""Output paths: every stride in JSON, CSV and the table, at a cost linear in the strides."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import springleg as sl
from conftest import EXAMPLES
from springleg.cli import TABLE_ROWS, main
from springleg.engine import results as results_module
from springleg.io.output import STRIDE_CSV_COLUMNS, write_strides_csv


@pytest.fixture(scope="module")
def human():
    cfg = sl.load_config(EXAMPLES / "human.toml")
    return cfg, sl.simulate(cfg.model, cfg.initial, 60)


def _count_columns(monkeypatch):
    calls = []
    original = results_module.StrideTable._column

    def counted(self, name):
        calls.append(name)
        return original(self, name)

    monkeypatch.setattr(results_module.StrideTable, "_column", counted)
    return calls


@pytest.mark.parametrize("strides", [6, 60])
def test_json_and_csv_form_each_column_once(monkeypatch, tmp_path, human, strides):
    """Version 0.1 formed every column for every row (quadratic in strides): the number of
    column formations must not grow with the number of strides."""
    cfg, _ = human
    res = sl.simulate(cfg.model, cfg.initial, strides)
    calls = _count_columns(monkeypatch)
    res.to_dict()
    assert len(calls) == len(res.strides.names)
    calls.clear()
    write_strides_csv(res, tmp_path / "s.csv")
    assert len(calls) == len(STRIDE_CSV_COLUMNS) - 1  # "stride" is the row number


def test_rows_agree_with_columns_and_single_rows(human):
    """Three readings of the same records agree: whole columns, all rows, one row alone."""
    _, res = human
    rows = res.strides.rows()
    assert len(rows) == res.n_strides
    for name in ("apex_height", "stance_time", "touchdown_leg_angle", "energy"):
        np.testing.assert_array_equal([r[name] for r in rows], res.strides[name])
    for i in (0, 17, -1):
        assert res.strides.row(i) == rows[i]
    assert isinstance(rows[0]["steps"], int) and isinstance(rows[0]["liftoff_event"], str)
    with pytest.raises(IndexError):
        res.strides.row(res.n_strides)


def test_csv_reads_back_exactly(tmp_path, human):
    _, res = human
    path = write_strides_csv(res, tmp_path / "strides.csv")
    with path.open() as fh:
        table = list(csv.DictReader(fh))
    assert [int(r["stride"]) for r in table] == list(range(1, res.n_strides + 1))
    np.testing.assert_array_equal(
        [float(r["apex_height"]) for r in table], res.strides["apex_height"]
    )
    np.testing.assert_array_equal([int(r["steps"]) for r in table], res.strides["steps"])


def test_json_holds_every_stride_exactly(capsys):
    code = main(["simulate", str(EXAMPLES / "human.toml"), "--json", "--strides", "75"])
    out, _ = capsys.readouterr()
    assert code == 0
    doc = json.loads(out)
    cfg = sl.load_config(EXAMPLES / "human.toml")
    res = sl.simulate(cfg.model, cfg.initial, 75, settings=cfg.settings)
    assert doc["strides_completed"] == 75 == len(doc["strides"])
    assert [s["stride"] for s in doc["strides"]] == list(range(1, 76))
    assert [s["apex_height"] for s in doc["strides"]] == res.strides["apex_height"].tolist()


def test_table_shows_the_ends_of_a_long_run_and_says_so(capsys):
    n = 3 * TABLE_ROWS
    code = main(["simulate", str(EXAMPLES / "human.toml"), "--strides", str(n)])
    out, _ = capsys.readouterr()
    assert code == 0
    half = TABLE_ROWS // 2
    assert f"strides {half + 1} to {n - half} ({n - TABLE_ROWS} strides) not shown" in out
    rows = [line.split() for line in out.splitlines()]
    labels = [r[0] for r in rows if r and (r[0].isdigit() or r == ["..."])]
    shown = list(range(1, half + 1)) + list(range(n - half + 1, n + 1))
    assert labels == [str(i) for i in shown[:half]] + ["..."] + [str(i) for i in shown[half:]]
    assert "…" not in out  # no number is cut short
