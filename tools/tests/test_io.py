"""Parsing of the trainer's text outputs, on files the tests write."""
import math

import numpy as np
import pytest

import rlarm_io
from rlarm_io import FormatError

LOG_HEAD = ",".join(rlarm_io.LOG_COLUMNS)


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_log_parses(tmp_path):
    p = write(tmp_path, "log.csv", LOG_HEAD + "\n"
              "1,100,4800,100,400000,-3.5,4000,800,12,,1.5\n"
              "2,200,4700,100,390000,-3.0,3900,800,10,6.25,1.4\n")
    d = rlarm_io.read_log(p)
    assert d["cycle"].tolist() == [1, 2]
    assert d["successes"].dtype == np.int64
    assert d["steps"].tolist() == [400000, 390000]
    assert math.isnan(d["arrival_speed"][0]) and d["arrival_speed"][1] == 6.25
    assert d["wall_s"].tolist() == [1.5, 1.4]


def test_log_header_must_match(tmp_path):
    p = write(tmp_path, "log.csv", "cycle,successes\n1,2\n")
    with pytest.raises(FormatError, match="header"):
        rlarm_io.read_log(p)


def test_log_bad_number_names_line_and_column(tmp_path):
    p = write(tmp_path, "log.csv", LOG_HEAD + "\n1,abc,0,0,0,0,0,0,0,0,0\n")
    with pytest.raises(FormatError, match=r"log.csv:2: column successes"):
        rlarm_io.read_log(p)


def test_log_collisions_are_obstacles_plus_limits(tmp_path):
    p = write(tmp_path, "log.csv", LOG_HEAD + "\n1,0,10,0,0,0,4,5,0,,0\n")
    with pytest.raises(FormatError, match="obstacle_hits"):
        rlarm_io.read_log(p)


def test_log_cycles_consecutive(tmp_path):
    p = write(tmp_path, "log.csv", LOG_HEAD + "\n1,0,0,0,0,0,0,0,0,,0\n3,0,0,0,0,0,0,0,0,,0\n")
    with pytest.raises(FormatError, match="cycle 3, expected 2"):
        rlarm_io.read_log(p)


def test_log_missing_file():
    with pytest.raises(FormatError, match="cannot open"):
        rlarm_io.read_log("/nonexistent/log.csv")


def test_eval_parses(tmp_path):
    p = write(tmp_path, "eval.csv", ",".join(rlarm_io.EVAL_COLUMNS) + "\n"
              "grid017,3.1,-0.5,reachable,success,21,4.5,2.25\n"
              "motion1,1.0,-1.2,reachable,collision,9,,3.0\n"
              "rand0003,5.4,0.2,trapped,timeout,100,,0.5\n")
    d = rlarm_io.read_eval(p)
    assert d["start"].tolist() == ["grid017", "motion1", "rand0003"]
    assert d["outcome"].tolist() == ["success", "collision", "timeout"]
    assert d["steps"].tolist() == [21, 9, 100]
    assert d["arrival_speed"][0] == 4.5 and np.isnan(d["arrival_speed"][1:]).all()
    assert d["torque_change"].tolist() == [2.25, 3.0, 0.5]


def test_eval_rejects_unknown_outcome(tmp_path):
    p = write(tmp_path, "eval.csv", ",".join(rlarm_io.EVAL_COLUMNS) + "\n"
              "a,1,1,reachable,crash,3,,1.0\n")
    with pytest.raises(FormatError, match="outcome"):
        rlarm_io.read_eval(p)


def test_trace_parses(tmp_path):
    head = ",".join(rlarm_io.TRACE_COLUMNS)
    rows = ["0,0.00,1,0,0.5,0,3,-2,10,0.1,-0.2,0.3,-0.1,none",
            "1,0.02,1.1,5,0.4,-5,0,0,12,0.1,-0.2,0.3,0.0,success"]
    d = rlarm_io.read_trace(write(tmp_path, "trace_motion1.csv", head + "\n" + "\n".join(rows)))
    assert d["step"].tolist() == [0, 1]
    assert d["tau1"].tolist() == [3.0, 0.0]
    assert rlarm_io.trace_outcome(d) == "success"


def test_trace_rejects_gaps(tmp_path):
    head = ",".join(rlarm_io.TRACE_COLUMNS)
    p = write(tmp_path, "t.csv", head + "\n0,0,0,0,0,0,0,0,0,0,0,0,0,none\n"
              "2,0,0,0,0,0,0,0,0,0,0,0,0,none\n")
    with pytest.raises(FormatError, match="steps"):
        rlarm_io.read_trace(p)


def test_cspace_from_lines():
    lines = ["i1,i2,theta1,theta2,label", "0,0,1.0,-1.0,0", "0,1,1.0,1.0,2",
             "1,0,2.0,-1.0,1", "1,1,2.0,1.0,2"]
    t1, t2, lab = rlarm_io.cspace_grid(rlarm_io.read_cspace("cspace", lines=lines))
    assert t1.tolist() == [1.0, 2.0] and t2.tolist() == [-1.0, 1.0]
    assert lab.tolist() == [[0, 2], [1, 2]]


def test_tablesize(tmp_path):
    p = write(tmp_path, "ts.csv", ",".join(rlarm_io.TABLESIZE_COLUMNS) + "\n"
              "1024,20480,f32,50,30,20,100\n4096,40960,q15,70,20,10,100\n")
    d = rlarm_io.read_tablesize(p)
    assert d["flash_bytes"].tolist() == [20480, 40960]
    assert d["format"].tolist() == ["f32", "q15"]
