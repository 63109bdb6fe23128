"""FMU state (get/set, serialize/deserialize), reset and seeds: bit for bit."""

from __future__ import annotations

import math

import numpy as np

from fmu_helpers import bits

H = 1e-3
OUTPUTS = ("x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "phi_dot", "theta_dot",
           "psi_dot", "meas_x", "meas_y", "meas_z", "meas_phi", "meas_theta", "meas_psi",
           "d_x", "d_y", "d_z", "d_phi", "d_theta", "d_psi", "U_p")
W0 = math.sqrt(0.650 * 9.81 / (4 * 2.980e-6))

# disturbances and sensor noise on, so the generators' states are part of what must come back
NOISY = dict(disturbances=True, disturbance_seed=42, noise_std_pos=0.01, noise_std_att=0.002,
             noise_seed=7, z0=2.0, dist_gain_phi=0.2, dist_gain_theta=0.2)


def wobble(k, t):
    """Rotor speeds that change every step (deterministic)."""
    return {f"omega{i}": W0 + 3.0 * math.sin(0.9 * t + i) for i in range(1, 5)}


def _same_bits(a, b):
    return np.array_equal(bits(a), bits(b))


def _first_difference(a, b, names):
    diff = np.argwhere(bits(a) != bits(b))
    if len(diff) == 0:
        return "identical"
    k, j = diff[0]
    return f"first difference at row {k}, {names[j]}: {a[k, j]!r} vs {b[k, j]!r}"


def test_get_set_fmu_state_rolls_back_bit_for_bit(plant):
    s = plant()
    s.initialize(NOISY)
    n = 1500  # crosses t = 1 s, where d_psi draws a new sample
    s.run(n, H, OUTPUTS, inputs=wobble)
    state = s.fmu.getFMUstate()
    t0 = n * H
    _, a = s.run(n, H, OUTPUTS, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    s.fmu.setFMUstate(state)
    _, b = s.run(n, H, OUTPUTS, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    assert _same_bits(a, b), "after fmi2SetFMUstate: " + _first_difference(a, b, OUTPUTS)
    # and once more: a state can be set many times
    s.fmu.setFMUstate(state)
    _, c = s.run(n, H, OUTPUTS, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    assert _same_bits(a, c), "second fmi2SetFMUstate: " + _first_difference(a, c, OUTPUTS)
    s.fmu.freeFMUstate(state)


def test_serialized_state_rolls_back_bit_for_bit(plant):
    s = plant()
    s.initialize(NOISY)
    n = 1200
    s.run(n, H, OUTPUTS, inputs=wobble)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)
    assert isinstance(blob, bytes) and len(blob) > 0
    t0 = n * H
    _, a = s.run(n, H, OUTPUTS, inputs=lambda k, t: wobble(k + n, t), t0=t0)

    restored = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(restored)
    s.fmu.freeFMUstate(restored)
    _, b = s.run(n, H, OUTPUTS, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    assert _same_bits(a, b), "after fmi2DeSerializeFMUstate + fmi2SetFMUstate: " + \
        _first_difference(a, b, OUTPUTS)

    # the serialized state also restores a second, fresh instance
    other = plant(instance_name="other")
    other.initialize(NOISY)
    st = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(st)
    other.fmu.freeFMUstate(st)
    _, c = other.run(n, H, OUTPUTS, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    assert _same_bits(a, c), "serialized state in another instance: " + \
        _first_difference(a, c, OUTPUTS)


def test_serialization_is_stable(plant):
    """Serializing the same state twice gives the same bytes (no addresses, no clocks)."""
    s = plant()
    s.initialize(NOISY)
    s.run(300, H, OUTPUTS, inputs=wobble)
    st = s.fmu.getFMUstate()
    a = s.fmu.serializeFMUstate(st)
    b = s.fmu.serializeFMUstate(st)
    s.fmu.freeFMUstate(st)
    assert a == b


def test_reset_reproduces_the_first_run(plant):
    s = plant()
    n = 2000
    s.initialize(NOISY)
    _, a = s.run(n, H, OUTPUTS, inputs=wobble)
    s.fmu.terminate()
    s.fmu.reset()
    s.initialize(NOISY)
    _, b = s.run(n, H, OUTPUTS, inputs=wobble)
    assert _same_bits(a, b), "after fmi2Reset: " + _first_difference(a, b, OUTPUTS)

    # reset without terminate (from step mode) too
    s.fmu.reset()
    s.initialize(NOISY)
    _, c = s.run(n, H, OUTPUTS, inputs=wobble)
    assert _same_bits(a, c), "after fmi2Reset from step mode: " + _first_difference(a, c, OUTPUTS)


def _noisy_run(plant, name, **seeds):
    s = plant(instance_name=name)
    s.initialize({**NOISY, **seeds})
    _, y = s.run(3000, H, OUTPUTS, inputs=wobble)
    s.free()
    return y


def test_same_seeds_same_bits_different_seeds_differ(plant):
    a = _noisy_run(plant, "a")
    b = _noisy_run(plant, "b")
    assert _same_bits(a, b), "same seeds, different results: " + _first_difference(a, b, OUTPUTS)

    col = {n: i for i, n in enumerate(OUTPUTS)}
    c = _noisy_run(plant, "c", disturbance_seed=43)
    for name in ("d_phi", "d_theta", "d_psi"):
        assert not np.array_equal(a[:, col[name]], c[:, col[name]]), \
            f"disturbance_seed 42 and 43 give the same {name}"
    # the sensor noise has its own seed: same noise_seed, same noise on the true values
    noise_a = a[:, col["meas_x"]] - a[:, col["x"]]
    noise_c = c[:, col["meas_x"]] - c[:, col["x"]]
    np.testing.assert_allclose(noise_a, noise_c, atol=1e-9,
                               err_msg="changing disturbance_seed changed the sensor noise")

    d = _noisy_run(plant, "d", noise_seed=8)
    for name in ("meas_x", "meas_y", "meas_z", "meas_phi", "meas_theta", "meas_psi"):
        assert not np.array_equal(a[:, col[name]], d[:, col[name]]), \
            f"noise_seed 7 and 8 give the same {name}"
    for name in ("x", "y", "z", "phi", "d_phi", "d_psi"):
        assert _same_bits(a[:, col[name]], d[:, col[name]]), \
            f"changing noise_seed changed the true {name}"


def test_noise_statistics(plant):
    """meas_* = true + N(0, std): check the sample standard deviation roughly."""
    s = plant()
    s.initialize(dict(disturbances=False, noise_std_pos=0.01, noise_std_att=0.002, noise_seed=3,
                      z0=1.0))
    names = ("x", "meas_x", "phi", "meas_phi")
    _, y = s.run(4000, H, names)
    ex, ephi = y[1:, 1] - y[1:, 0], y[1:, 3] - y[1:, 2]
    assert abs(np.std(ex) / 0.01 - 1) < 0.1 and abs(np.mean(ex)) < 0.001
    assert abs(np.std(ephi) / 0.002 - 1) < 0.1 and abs(np.mean(ephi)) < 0.0002


def test_state_with_rotor_lag_and_sensor_delay(plant):
    """The rotor speeds (motor_tau) and the delay line (sensor_delay_samples) are part of the
    FMU state: restored in place and, serialized, into an instance started without them."""
    outputs = OUTPUTS + ("omega1_applied", "omega2_applied", "f3", "U_phi")
    lagged = dict(NOISY, motor_tau=0.03, sensor_delay_samples=25)
    s = plant()
    s.initialize(lagged)
    n = 700
    s.run(n, H, outputs, inputs=wobble)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    t0 = n * H
    _, a = s.run(n, H, outputs, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    s.fmu.setFMUstate(state)
    s.fmu.freeFMUstate(state)
    _, b = s.run(n, H, outputs, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    assert _same_bits(a, b), "after fmi2SetFMUstate: " + _first_difference(a, b, outputs)

    other = plant(instance_name="other")
    other.initialize(NOISY)  # no lag, no delay: the state brings both
    st = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(st)
    other.fmu.freeFMUstate(st)
    _, c = other.run(n, H, outputs, inputs=lambda k, t: wobble(k + n, t), t0=t0)
    assert _same_bits(a, c), "serialized state in another instance: " + \
        _first_difference(a, c, outputs)
    # the features act: the applied speed lags the command, the measurement lags the truth
    assert not np.array_equal(a[:, outputs.index("meas_z")], a[:, outputs.index("z")])
