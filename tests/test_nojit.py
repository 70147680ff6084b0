"""The kernels run uncompiled (SPRINGLEG_DISABLE_JIT=1) and give the compiled answer."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

import springleg as sl
from conftest import ROOT

SCRIPT = """
import json, springleg as sl
from springleg._kernels import _jit
cfg = sl.load_config("examples/edubot-tripod.toml")
res = sl.simulate(cfg.model, cfg.initial, 3)
print(json.dumps({"disabled": _jit.DISABLED, "apex": list(res.strides["apex_height"]),
                  "apex_speed": list(res.strides["apex_speed"]), "outcome": res.outcome.label}))
"""


def test_uncompiled_kernels_match_compiled():
    env = dict(os.environ, SPRINGLEG_DISABLE_JIT="1")
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT],
        cwd=ROOT,
        env=env,
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    doc = json.loads(out.stdout)
    assert doc["disabled"] is True
    cfg = sl.load_config(ROOT / "examples" / "edubot-tripod.toml")
    res = sl.simulate(cfg.model, cfg.initial, 3)
    assert doc["outcome"] == res.outcome.label
    np.testing.assert_allclose(doc["apex"], res.strides["apex_height"], rtol=1e-12)
    np.testing.assert_allclose(doc["apex_speed"], res.strides["apex_speed"], rtol=1e-12)
