"""Environment configuration is validated strictly."""

import pytest

from jax_env.config import EnvConfig


def test_defaults_are_the_spec_constants():
    c = EnvConfig()
    assert (c.r_success, c.p_out, c.r_box, c.p_coll, c.p_time, c.d_safe) == (10.0, -0.1, 0.1, -0.1, -0.005, 0.2)
    assert (c.robot_speed, c.robot_yaw_rate, c.max_steps) == (0.15, 0.75, 300)


def test_unknown_key_is_an_error():
    with pytest.raises(ValueError, match="unknown env config key.*robot_sped"):
        EnvConfig.from_dict({"robot_sped": 0.2})


@pytest.mark.parametrize("d", [{"reward": "dense"}, {"speed_ratio_low": 0.6, "speed_ratio_high": 0.5},
                               {"substeps": 0}, {"mover_area_low": [0.6, 0.0], "mover_area_high": [0.5, 0.4]},
                               {"mover_reward": "zero_sum", "mover_r_success": -10.0},
                               {"mover_reward": "zero_sum", "mover_r_fell": -10.0}, {"mover_action": "speed"},
                               {"mover_base": "pattern"}, {"mover_residual": 0.0}])
def test_bad_values_are_errors(d):
    with pytest.raises(ValueError):
        EnvConfig.from_dict(d)


def test_from_dict_round_trip():
    c = EnvConfig.from_dict({"robot_area_low": [0.2, -0.5, 0.06], "reward": "vanilla"})
    assert c.robot_area_low == (0.2, -0.5, 0.06) and c.reward == "vanilla"
