"""A gnuplot run of the real scripts produces non-empty PNGs; the whole pipeline on a
small synthetic run folder."""
import os
import shutil

import pytest

import figures
import synth

PNG = b"\x89PNG\r\n\x1a\n"
pytestmark = pytest.mark.skipif(shutil.which("gnuplot") is None, reason="needs gnuplot")


def is_png(path):
    with open(path, "rb") as fh:
        head = fh.read(8)
    return head == PNG and os.path.getsize(path) > 1000


def test_learning_png(tmp_path):
    run = tmp_path / "case2-s1"
    run.mkdir()
    synth.synth_log(str(run / "log.csv"), "case2", cycles=12)
    p = figures.Plotter(str(tmp_path / "fig"), verbose=False)
    log = figures.rlarm_io.read_log(str(run / "log.csv"))
    out = figures.learning(p, str(run), "case2-s1", "case2", log, None)
    assert is_png(out)


def test_pipeline(tmp_path):
    runs = tmp_path / "runs"
    synth.make_run(str(runs / "case2-s1"), "case2", cycles=10)
    synth.make_run(str(runs / "case1-s1"), "case1", cycles=10, tables=False)
    out = tmp_path / "fig"
    rc = figures.main(["--run", str(runs / "case2-s1"), "--compare", str(runs / "case1-s1"),
                       str(runs / "case2-s1"), "--out", str(out),
                       "--tablesize", str(tmp_path / "none.csv")])
    assert rc == 0
    names = ["case2-s1_learning", "case2-s1_V", "case2-s1_mu", "case2-s1_sigma",
             "case2-s1_cspace", "case2-s1_workspace_motion1", "case2-s1_trace_motion1",
             "case2-s1_workspace_motion2", "case2-s1_trace_motion2", "learning_compare"]
    for n in names:
        assert is_png(out / (n + ".png")), n
    assert figures.main(["--copy-main", str(tmp_path / "readme"), "--out", str(out)]) == 0
    assert is_png(tmp_path / "readme" / "V.png")
    assert is_png(tmp_path / "readme" / "learning_compare.png")


def test_tablesize_png(tmp_path):
    csv = tmp_path / "tablesize.csv"
    csv.write_text("size_cells,flash_bytes,format,successes,collisions,timeouts,starts\n"
                   "1024,20480,f32,50,30,20,100\n4096,81920,f32,70,20,10,100\n"
                   "4096,40960,q15,68,22,10,100\n")
    p = figures.Plotter(str(tmp_path / "fig"), verbose=False)
    assert is_png(figures.tablesize(p, str(csv)))
