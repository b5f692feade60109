"""The machine's readings around a build (scripts/machine.py) and the benchmark's report of them."""

import json

import pytest
from helpers import SCRIPTS, load_script

machine = load_script("machine")

STAT = """cpu  4834637 43717 455905 6259336 19431 0 8321 34544 0 0
cpu0 2417318 21858 227952 3129668 9715 0 4160 17272 0 0
intr 123
"""


def test_cpu_ticks_reads_the_steal_column_and_the_total_of_the_first_eight():
    steal, total = machine.cpu_ticks(STAT)
    assert steal == 34544
    assert total == 4834637 + 43717 + 455905 + 6259336 + 19431 + 0 + 8321 + 34544


@pytest.mark.parametrize("text", ["", "intr 1 2 3\n", "cpu 1 2 3\n"])
def test_cpu_ticks_of_a_missing_or_malformed_table_is_zero_not_an_error(text):
    assert machine.cpu_ticks(text) == (0, 0)


def test_cpu_ticks_of_this_machine_grow():
    steal0, total0 = machine.cpu_ticks()
    machine.probe()
    steal1, total1 = machine.cpu_ticks()
    assert steal1 >= steal0 and total1 > total0


def test_the_probe_is_q_learning_speed_in_millions_of_steps_per_second():
    assert 0.1 < machine.probe() < 1000  # tens of M steps/s on the course's machine


def test_summarize_takes_the_median_probe_and_the_steal_share_of_all_ticks():
    readings = {"01_a": {"probe": 50.0, "steal_ticks": 10, "ticks": 100},
                "02_b": {"probe": 40.0, "steal_ticks": 0, "ticks": 300},
                "03_c": {"probe": 45.0, "steal_ticks": 30, "ticks": 100},
                "A1_x": {"probe": 1.0, "steal_ticks": 500, "ticks": 500}}
    assert machine.summarize(readings, ["01_a", "02_b", "03_c"]) == {"notebooks": 3, "probe": 45.0, "steal_percent": 8.0}
    assert machine.summarize(readings, ["01_a", "02_b"])["probe"] == 45.0  # an even count: the mean of the middle two
    assert machine.summarize(readings, ["99_missing"]) is None
    no_time = {"01_a": {"probe": 50.0, "steal_ticks": 0, "ticks": 0}}
    assert machine.summarize(no_time, ["01_a"])["steal_percent"] is None


def test_the_benchmark_reports_the_machine_beside_the_acts_total(tmp_path, monkeypatch, capsys):
    monkeypatch.syspath_prepend(str(SCRIPTS))
    bench = load_script("bench")
    monkeypatch.setattr(bench, "ROOT", tmp_path)
    cells = {"01_a": [{"cell": 0, "seconds": 50.0, "first_line": "x = 1"}],
             "02_b": [{"cell": 0, "seconds": 45.0, "first_line": "y = 2"}]}
    readings = {"01_a": {"probe": 45.0, "steal_ticks": 5, "ticks": 100},
                "02_b": {"probe": 45.0, "steal_ticks": 15, "ticks": 100}}
    (tmp_path / "cell_timings.json").write_text(json.dumps(cells))
    (tmp_path / "machine.json").write_text(json.dumps(readings))
    bench.report_cells(tmp_path / "cell_timings.json", probe_now=60.0)
    out = capsys.readouterr().out
    assert "all acts" in out and "95.0 s" in out
    assert "Q-learning at 45.0 M steps/s (median over the acts)" in out and "now 60.0, a ratio of 0.75" in out
    assert "the host stole 10.0 % of the CPU time" in out


CPUINFO = """processor\t: 0
vendor_id\t: AuthenticAMD
model name\t: AMD EPYC 7B13
flags\t\t: fpu sse sse2 pni ssse3 cx16 sse4_1 sse4_2 popcnt lahf_lm avx avx2 bmi1 bmi2 f16c fma abm movbe xsave
processor\t: 1
model name\t: AMD EPYC 7B13
"""


def test_the_simd_level_is_the_highest_whose_flags_are_all_there():
    model, flags = machine._cpuinfo(CPUINFO)
    assert model == "AMD EPYC 7B13" and "avx2" in flags
    assert machine.simd_level(flags) == "x86-64-v3"
    assert machine.simd_level(flags - {"fma"}) == "x86-64-v2"  # one flag missing drops the level
    assert machine.simd_level(flags | machine.X86_LEVELS["x86-64-v4"]) == "x86-64-v4"
    assert machine.simd_level({"sse2"}) == "x86-64" and machine.simd_level(set()) == "unknown"
    assert machine._cpuinfo("") == ("", set())


def test_the_record_names_the_cpu_the_blas_kernel_and_the_versions(monkeypatch):
    monkeypatch.setenv("OPENBLAS_CORETYPE", "Prescott")  # recorded as a setting (the loaded library keeps its kernel)
    record = machine.describe(CPUINFO)
    assert record["cpu"] == "AMD EPYC 7B13" and record["simd_level"] in ("x86-64-v3", "")
    assert record["blas"] and all({"library", "version", "kernel", "threads"} <= set(b) for b in record["blas"])
    assert {"python", "numpy", "scipy", "numba"} <= set(record["versions"])
    assert record["settings"] == {"OPENBLAS_CORETYPE": "Prescott"}
    json.dumps(record)  # the build writes it as JSON
    lines = machine.record_lines(record)
    assert lines[0].startswith("  CPU: AMD EPYC 7B13") and "kernel" in lines[1] and "OPENBLAS_CORETYPE=Prescott" in lines[-1]
