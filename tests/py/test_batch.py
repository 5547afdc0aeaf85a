"""vxp batch: parallel, resumable, and on a Dask LocalCluster on loopback."""

import json
import shutil

import pytest

from helpers import EXAMPLE, make_seq, vxp
from vxp.batch import run_batch


@pytest.fixture()
def root(tmp_path):
    r = tmp_path / "data"
    shutil.copytree(EXAMPLE, r / "TUD-Campus")
    make_seq(r, ["1,-1,10,20,30,60,50", "2,-1,12,20,30,60,60", "3,-1,14,20,30,60,55"], name="tiny")
    return r


def test_batch_writes_results_and_resumes(root, tmp_path):
    out = tmp_path / "out"
    r = vxp("batch", root, "--out", out, "--jobs", "2")
    assert r.returncode == 0, r.stderr
    for name in ("TUD-Campus", "tiny"):
        assert (out / f"{name}.txt").is_file() and json.loads((out / f"{name}.json").read_text())["atoms"] is not None
    s = json.loads((out / "summary.json").read_text())
    assert s["done"] == 2 and s["failed"] == 0
    # unchanged: skipped; changed detections: explained again
    r = vxp("batch", root, "--out", out)
    assert json.loads((out / "summary.json").read_text())["skipped"] == 2
    with open(root / "tiny" / "det" / "det.txt", "a") as fh:
        fh.write("4,-1,16,20,30,60,52\n")
    run_batch(root, "pedestrians", out)
    s = json.loads((out / "summary.json").read_text())
    assert {x["sequence"]: x["status"] for x in s["sequences"]} == {"TUD-Campus": "skipped", "tiny": "done"}


def test_batch_reports_a_bad_sequence_and_goes_on(root, tmp_path):
    (root / "tiny" / "det" / "det.txt").write_text("1,-1,x,20,30,60,50\n")
    out = tmp_path / "out"
    r = vxp("batch", root, "--out", out)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    s = json.loads((out / "summary.json").read_text())
    bad = next(x for x in s["sequences"] if x["sequence"] == "tiny")
    assert bad["status"] == "failed" and "det.txt:1:" in bad["error"]
    assert (out / "TUD-Campus.txt").is_file() and not (out / "tiny.txt").exists()


def test_batch_on_a_dask_local_cluster(root, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                                  dashboard_address=None, processes=True) as cluster:
        s = run_batch(root, "pedestrians", tmp_path / "out", executor="dask", scheduler=cluster.scheduler_address)
    assert s["done"] == 2 and s["failed"] == 0
    assert (tmp_path / "out" / "TUD-Campus.txt").read_text().strip()
