"""The summary's numbers on logs whose answers are known."""
import numpy as np

import summary
import synth
import rlarm_io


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


def test_curve_stats_known_answer(tmp_path):
    st = summary.curve_stats(rlarm_io.read_log(known_log(tmp_path) / "log.csv"))
    assert st["cycles"] == 200 and st["tail"] == 50
    # plateau: mean of cycles 151-200 (no spike there)
    assert st["plateau_s"] == 4000.0 and st["plateau_c"] == 500.0
    # trailing 5-cycle means: cycle 63 -> (1000 + 4 * 4000) / 5 = 3400 (> 5% off), 64 -> 4000
    assert st["reached"] == 64
    assert (st["best"], st["best_s"], st["best_c"]) == (114, 4400, 500)
    assert st["steps_end"] == 20.0


def test_plateau_includes_spike_when_in_last_quarter(tmp_path):
    run = tmp_path / "r"
    run.mkdir()
    s = np.full(8, 100)
    s[7] = 500                                    # last quarter = cycles 7-8
    synth.write_log(str(run / "log.csv"), s, np.zeros(8, int), np.full(8, 5000))
    st = summary.curve_stats(rlarm_io.read_log(run / "log.csv"))
    assert st["tail"] == 2 and st["plateau_s"] == 300.0
    assert st["reached"] is None                  # no 5-cycle mean within 5% of 300
    assert st["best"] == 8 and st["steps_end"] == 1.0


def test_eval_stats(tmp_path):
    p = tmp_path / "eval.csv"
    p.write_text(",".join(rlarm_io.EVAL_COLUMNS) + "\n"
                 "grid000,3,0,reachable,success,20,4.0,1.0\n"
                 "grid001,3,0,reachable,success,30,6.0,2.0\n"
                 "grid002,3,0,reachable,collision,5,,7.0\n"
                 "grid003,5.4,0,trapped,timeout,100,,0.0\n"
                 "motion1,1,1,reachable,success,33,9.0,5.0\n")
    e = summary.eval_stats(rlarm_io.read_eval(p))
    assert (e["n_reach"], e["n_all"]) == (3, 4)   # motion1 is left out of the rates
    assert abs(e["success_reach"] - 200 / 3) < 1e-9
    assert e["success_all"] == 50.0 and e["collision_all"] == 25.0 and e["timeout_all"] == 25.0
    assert e["arrival"] == 5.0 and e["steps_success"] == 25.0
    assert e["chatter"] == 1.5                      # over successes, motions left out
    assert e["motion1"] == ("success", 33) and e["motion2"] is None


def test_aggregate():
    assert summary.aggregate([10.0]) == "10"
    assert summary.aggregate([1.0, 3.0]) == "2 ± 1"                 # sample std (n-1)
    assert summary.aggregate([1.0, 2.0, 6.0], "minmax") == "3 [1-6]"
    assert summary.aggregate([None]) == "-"


def test_summary_text_and_groups(tmp_path):
    a = known_log(tmp_path, "case2-s1")
    b = known_log(tmp_path, "case2-s2")
    text = summary.summarize([str(a), str(b), str(a)])   # a twice: counted once
    assert "| **case2** (mean ± std) | 2 | 200 ± 0 | 4000 ± 0 | 500 ± 0 | 64 ± 0 |" in text
    assert "| paper case2 | 1 | 200 | ~4100 | ~700 | ~60 | 113: 4394, 369 | ~23 (cycle 200) |" in text
    assert summary.run_case("runs/case1-s12") == ("case1", 12)
