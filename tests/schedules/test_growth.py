import math

import pytest

from legged_gym.schedules import Growth, GrowthCfg


def test_gompertz_curve_values():
    g = Growth(GrowthCfg(), sim_dt=0.005)
    assert g.G == pytest.approx(math.exp(-math.exp(-3e-5 * -24000)))
    assert g.G == pytest.approx(0.128, abs=2e-3)
    g.step_count = 24000
    assert g.G == pytest.approx(1 / math.e)
    g.step_count = 300000  # "approach but never reach" full capacity
    assert 0.999 < g.G < 1.0


def test_torque_limit_and_frequency_follow_G():
    g = Growth(GrowthCfg(), sim_dt=0.005)
    g.step_count = 24000
    assert g.tau_limit == pytest.approx(7.05 + (23.5 - 7.05) / math.e)
    assert g.f_policy == pytest.approx(100 + 100 / math.e)
    full = Growth(GrowthCfg(fixed_G=1.0), sim_dt=0.005)
    assert (full.tau_limit, full.f_policy) == (23.5, 200.0)


@pytest.mark.parametrize("G", [0.13, 1 / math.e, 0.7, 0.999])
def test_substep_accumulator_average_frequency(G):
    g = Growth(GrowthCfg(fixed_G=G), sim_dt=0.005)
    counts = [g.substeps() for _ in range(2000)]
    assert set(counts) <= {1, 2}
    policy_rate = len(counts) / (sum(counts) * 0.005)
    assert policy_rate == pytest.approx(g.f_policy, rel=1e-3)


def test_accumulator_at_full_and_start_frequency_is_exact():
    assert [Growth(GrowthCfg(fixed_G=1.0), 0.005).substeps() for _ in range(5)] == [1] * 5
    g = Growth(GrowthCfg(fixed_G=0.0), 0.005)
    assert [g.substeps() for _ in range(5)] == [2] * 5


def test_state_dict_round_trip_restores_G():
    g = Growth(GrowthCfg(), 0.005)
    for _ in range(1234):
        g.substeps()
    h = Growth(GrowthCfg(), 0.005)
    h.load_state_dict(g.state_dict())
    assert h.G == g.G and h.substeps() == g.substeps()


def test_fixed_G_out_of_range_is_rejected():
    with pytest.raises(ValueError, match="fixed_G"):
        Growth(GrowthCfg(fixed_G=1.5), 0.005)
