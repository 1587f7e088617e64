"""The summary's numbers (`rlarm summary --json`, learn/summary.h) on logs whose
answers are known, and the Markdown built from them."""
import numpy as np

import rlarm_io
import summary
import synth


def known_log(tmp_path, name="case2-s1"):
    """200 cycles: 1000 successes up to cycle 59, 4000 from 60 on, one spike of 4400 at
    cycle 114; collisions 3000 then 500; 100,000 steps per cycle (20 per trial)."""
    s = np.where(np.arange(1, 201) < 60, 1000, 4000)
    s[113] = 4400
    c = np.where(np.arange(1, 201) < 60, 3000, 500)
    run = tmp_path / name
    run.mkdir()
    synth.write_log(str(run / "log.csv"), s, c, np.full(200, 100000))
    return run


def test_curve_known_answer(tmp_path):
    st = rlarm_io.summary(None, known_log(tmp_path))["curve"]
    assert st["cycles"] == 200 and st["tail"] == 50
    # plateau: mean of cycles 151-200 (no spike there)
    assert st["plateau_s"] == 4000.0 and st["plateau_c"] == 500.0
    # trailing 5-cycle means: cycle 63 -> (1000 + 4 * 4000) / 5 = 3400 (> 5% off), 64 -> 4000
    assert st["reached"] == 64
    assert (st["best"], st["best_s"], st["best_c"]) == (114, 4400, 500)
    assert st["steps_per_trial"] == 20.0


def test_plateau_includes_spike_when_in_last_quarter(tmp_path):
    run = tmp_path / "r"
    run.mkdir()
    s = np.full(8, 100)
    s[7] = 500                                    # last quarter = cycles 7-8
    synth.write_log(str(run / "log.csv"), s, np.zeros(8, int), np.full(8, 5000), trials=1000)
    st = rlarm_io.summary(None, run)["curve"]
    assert st["tail"] == 2 and st["plateau_s"] == 300.0
    assert st["reached"] is None                  # no 5-cycle mean within 5% of 300
    # steps per trial from the log's own trials (1000 a cycle), not 5,000
    assert st["best"] == 8 and st["steps_per_trial"] == 5.0


def test_reached_is_two_sided(tmp_path):
    """A curve that overshoots: the trailing mean at 110% of the plateau is not "within 5%"."""
    run = tmp_path / "r"
    run.mkdir()
    s = np.array([1100] * 8 + [1000] * 8)         # plateau 1000 (cycles 13-16)
    synth.write_log(str(run / "log.csv"), s, np.zeros(16, int), np.full(16, 5000))
    st = rlarm_io.summary(None, run)["curve"]
    assert st["plateau_s"] == 1000.0
    # cycles 6-10: 1060 (6% off); cycles 7-11: 1040 (4%): a one-sided test would say cycle 5
    assert st["reached"] == 11
    assert rlarm_io.summary(None, run)["paper"] is None   # no tables: preset unknown


def test_eval_counts_every_start(tmp_path):
    run = known_log(tmp_path)
    (run / "eval.csv").write_text(",".join(rlarm_io.EVAL_COLUMNS) + "\n"
                                  "grid000,3,0,reachable,success,20,4.0,1.0\n"
                                  "grid001,3,0,reachable,success,30,6.0,2.0\n"
                                  "grid002,3,0,reachable,collision,5,,7.0\n"
                                  "grid003,5.4,0,trapped,timeout,100,,0.0\n"
                                  "motion1,1,1,reachable,success,40,8.0,6.0\n")
    e = summary.eval_stats(rlarm_io.summary(None, run)["eval"])
    assert (e["n_reach"], e["n_all"]) == (4, 5)   # the motions are starts of the set
    assert e["success_reach"] == 75.0
    assert e["success_all"] == 60.0 and e["collision_all"] == 20.0 and e["timeout_all"] == 20.0
    assert e["arrival"] == 6.0 and e["steps_success"] == 30.0 and e["chatter"] == 3.0
    assert e["motion1"] == ("success", 40) and e["motion2"] is None


def test_bad_eval_names_line_and_column(tmp_path):
    run = known_log(tmp_path)
    (run / "eval.csv").write_text(",".join(rlarm_io.EVAL_COLUMNS) + "\n"
                                  "grid000,3,0,reachable,success,20,4.0,1.0\n"
                                  "grid001,3,0,reachable,crash,30,6.0,2.0\n")
    try:
        rlarm_io.summary(None, run)
    except rlarm_io.FormatError as e:
        assert "eval.csv:3: outcome" in str(e)
    else:
        raise AssertionError("a bad outcome was accepted")


def test_aggregate():
    assert summary.aggregate([10.0]) == "10"
    assert summary.aggregate([1.0, 3.0]) == "2 ± 1"                 # sample std (n-1)
    assert summary.aggregate([1.0, 2.0, 6.0], "minmax") == "3 [1-6]"
    assert summary.aggregate([None]) == "-"


def test_summary_text_and_groups(tmp_path):
    a = known_log(tmp_path, "case2-s1")
    b = known_log(tmp_path, "case2-s2")
    synth.synth_tables(str(a / "tables.bin"), "case2")     # the preset: the paper's row
    text = summary.summarize([str(a), str(b), str(a)])   # a twice: counted once
    assert "| **case2** (mean ± std) | 2 | 200 ± 0 | 4000 ± 0 | 500 ± 0 | 64 ± 0 |" in text
    assert "| paper case2 | 1 | 200 | ~4100 | ~700 | ~60 | 113: 4394, 369 | ~23 (cycle 200) |" in text
    assert summary.run_case("runs/case1-s12") == ("case1", 12)
