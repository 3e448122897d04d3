"""The robustness report lays the per-condition scenarios out a row per condition, a column per policy."""

from legged_gym.evaluation.report import condition_tables, write_report
from legged_gym.evaluation.robustness import ConditionResult


def result(label, success, vx_err):
    safety = {"tau_mean": 5.0, "tau_ratio": 0.9, "qdot_ratio": 1.1, "power_w": 100.0, "base_acc": 3.0, "limit_hits": 0.0}
    return ConditionResult(label, success, "vx_err_last_8s", vx_err, safety, {})


def test_joint_dynamics_gets_a_success_and_a_tracking_table_with_a_row_per_joint_model():
    labels = ["0 ms vx=0.5 middle", "15 ms vx=1.0 unitree, damping 2"]
    per_policy = {"a": {"joint_dynamics": [result(labels[0], 1.0, 0.05), result(labels[1], 0.25, 0.61)]},
                  "b": {"joint_dynamics": [result(labels[0], 0.5, 0.2), result(labels[1], 1.0, 0.1)]}}
    lines = condition_tables(per_policy, {"a": [0, 25], "b": [0, 0]}, "joint_dynamics")
    text = "\n".join(lines)
    assert "### Joint dynamics: success" in text and "| condition | a (trained 0-25 ms) | b (trained 0-0 ms) |" in text
    assert "| 15 ms vx=1.0 unitree, damping 2 | 0.25 | 1.00 |" in text
    assert "| 15 ms vx=1.0 unitree, damping 2 | 0.610 | 0.100 |" in text


def test_the_report_names_the_cpu_and_keeps_joint_dynamics_to_two_tables_aligned(tmp_path):
    long = "15 ms vx=1.0 corner 2.5/0.3/0.02/1.1"
    per_policy = {"a": {"joint_dynamics": [result("0 ms vx=0.5 middle", 1.0, 0.05), result(long, 0.5, 0.3)]}}
    path = tmp_path / "robustness.md"
    write_report(path, per_policy, "NEWTON", "robustness.py --all", 60.0, {"a": [0, 25]})
    text = path.read_text()
    assert "family" in text.splitlines()[2] and text.count("### Joint dynamics") == 2
    header, *rows = [line for line in text.splitlines() if line.startswith(("scenario ", "joint_dynamics "))]
    assert all(row.index(".000" if "middle" in row else ".500") + 4 == header.index("success") + 7 for row in rows)
