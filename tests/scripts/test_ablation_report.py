"""ablation.py writes its report and figures for any exports and runs, and names the fix when one is missing."""

from legged_gym.evaluation import ablation_report
from legged_gym.scripts import ablation
from legged_gym.utils.runs import PRETRAINED_ROOT


def test_the_report_has_each_policy_and_run(log_root, tmp_path, capsys):
    (run,) = (log_root / "go2_sata").iterdir()
    report = tmp_path / "report.md"
    argv = ["--policy", f"a={PRETRAINED_ROOT / 'go2_sata'}", "--policy", f"b={PRETRAINED_ROOT / 'go2_sata_no_biomech'}",
            "--run", f"a={run}", "--robots", "1", "--seconds", "1.5", "--protocol_robots", "0", "--trials", "0",
            "--sim_threads", "1", "--out", str(report)]
    assert ablation.main(argv) == 0
    text = report.read_text()
    for label in ("a", "b"):
        assert f"| {label} | 1.8 |" in text and f"| {label} | 0.5 |" in text
    assert "| policy | speed [m/s] | tracking_x |" in text  # the speed test's reward split by term
    assert "| a | 2 |" in text  # the run's curve milestones: two iterations
    assert "| b | 1000 |" in text  # no --run for b: the curves of its export's training/ events
    for png in ("ablation_curves.png", "ablation_speed_test.png", "ablation_gait.png"):
        assert (tmp_path / png).stat().st_size > 5_000


def test_a_policy_not_yet_exported_is_a_clear_error(tmp_path, capsys):
    assert ablation.main(["--policy", f"a={tmp_path}"]) == 2
    assert "train and export it" in capsys.readouterr().err
    assert ablation.main(["--policy", "no_label"]) == 2
    assert "LABEL=PATH" in capsys.readouterr().err


def test_a_run_stands_from_where_its_standing_fraction_holds_not_from_a_spike():
    its = list(range(100))
    stand = [0.4] + [0.0] * 49 + [0.3] * 10 + [0.6] * 40  # iteration 0: bases thrown up by a random policy
    (_, _, row) = ablation_report.curve_milestones({"r": {"Metrics/standing_fraction": (its, stand),
                                                   "Train/mean_reward": (its, [1.0] * 100)}})
    assert row.startswith("| r | 100 | 50 | 60 |")
