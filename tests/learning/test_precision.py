import pytest

from legged_gym.learning import precision
from tests.learning.test_estimator import make_runner


@pytest.mark.parametrize("requested, native, used", [(True, True, True), (True, False, False),
                                                     (False, True, False), (False, False, False)])
def test_bf16_is_used_only_where_asked_for_and_native(monkeypatch, capsys, requested, native, used):
    monkeypatch.setattr(precision, "native_bf16", lambda device: native)
    assert precision.resolve_mixed_precision(requested, "cpu") is used
    assert ("Mixed precision off" in capsys.readouterr().out) == (requested and not native)


def test_training_runs_in_fp32_on_a_cpu_without_native_bf16(monkeypatch, make_env):
    monkeypatch.setattr(precision, "native_bf16", lambda device: False)
    runner = make_runner(make_env, use_mixed_precision=True)
    assert runner.alg.use_mixed_precision is False
