"""scripts/sweep.py: DAF table, identical on dask (LocalCluster on 127.0.0.1) and serially."""
from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import sweep  # noqa: E402
from vbi import sweep_task  # noqa: E402


@pytest.fixture(scope="module")
def fmu_bytes(fmu_path):
    return fmu_path.read_bytes()


@pytest.fixture(scope="module")
def reference(fmu_bytes):
    return sweep_task.static_reference(fmu_bytes, {})


def test_static_reference_is_static(reference):
    """The crawl's peak midspan deflection is positive-down, the same order as the simply
    supported P L^3 / 48 EI for one axle load (the deck is continuous: less), and the unit
    braking response pushes the deck +X."""
    idx = {n: i for i, n in enumerate(reference["names"])}
    w = reference["crawl"][:, idx["sensor[1].w"]]
    p = 98100.0
    ss = p * 40.0 ** 3 / (48 * 2e11 * 0.03)
    assert 0.3 * ss < -w.min() < 2 * ss * 2
    assert reference["brake_per_decel"][idx["sensor[2].u"]] > 0


def test_dask_equals_serial(fmu_bytes, reference):
    from dask.distributed import Client, LocalCluster

    points = sweep.grid([20.0, 30.0], [4.0], [40.0], [1, 2], 1e-6)
    serial = sweep.run_serial(fmu_bytes, points, {}, progress=False)
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        dist = sweep.run_dask(fmu_bytes, points, {}, client, progress=False)
    assert serial == dist
    rows = sweep.daf_rows(serial, reference)
    for r in rows:
        assert 1.0 < r["DAF_w"] < 2.0
        assert 1.0 < r["DAF_u"] < 3.0
        assert r["DAF_V"] > 1.0
    # the road seeds differ (a rough road): different peaks
    assert serial[0]["w1"] != serial[1]["w1"]
