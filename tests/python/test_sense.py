"""tactile.sense.madgwick against `tactile orient` and simple cases."""
import numpy as np
import pytest

import tactile


def recording(n=400, seed=3):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 100.0
    gyr = np.column_stack([0.3 * np.sin(t), 0.2 * np.cos(1.3 * t), 0.1 + 0.0 * t]) + rng.normal(0, 0.01, (n, 3))
    acc = np.array([0.3, -0.2, 9.81]) + rng.normal(0, 0.05, (n, 3))
    mag = np.array([20.0, -3.0, -40.0]) + rng.normal(0, 0.5, (n, 3))
    return t, gyr, acc, mag


def test_at_rest_level_stays_level():
    n = 200
    q = tactile.sense.madgwick(np.zeros((n, 3)), np.tile([0, 0, 9.81], (n, 1)), rate_hz=100,
                               q0=[1, 0, 0, 0])
    assert q.shape == (n, 4)
    np.testing.assert_allclose(q, np.tile([1, 0, 0, 0], (n, 1)), atol=1e-12)


def test_gyro_only_integrates_a_constant_rate():
    n, rate = 100, 100.0
    q = tactile.sense.madgwick(np.tile([0, 0, 0.5], (n, 1)), np.tile([0, 0, 1.0], (n, 1)),
                               rate_hz=rate, gain=0.0, q0=[1, 0, 0, 0])
    angle = 2 * np.arctan2(q[-1, 3], q[-1, 0])
    assert angle == pytest.approx(0.5 * n / rate, rel=1e-3)


@pytest.mark.parametrize("variant", ["reference", "xio-c"])
@pytest.mark.parametrize("with_mag", [False, True])
def test_madgwick_is_the_clis(cli, tmp_path, variant, with_mag):
    t, gyr, acc, mag = recording()
    header = "t,ax,ay,az,gx,gy,gz" + (",mx,my,mz" if with_mag else "")
    columns = [t[:, None], acc, gyr] + ([mag] if with_mag else [])
    np.savetxt(tmp_path / "r.csv", np.hstack(columns), delimiter=",", header=header, comments="",
               fmt="%.17g")
    cli("orient", "--recording", tmp_path / "r.csv", "--rate", 100, "--variant", variant,
        "--gain", 0.05, "-o", tmp_path / "q.csv")
    expected = np.loadtxt(tmp_path / "q.csv", delimiter=",", skiprows=1)[:, 1:]
    q = tactile.sense.madgwick(gyr, acc, mag if with_mag else None, rate_hz=100, gain=0.05,
                               variant=variant)
    np.testing.assert_array_equal(q, expected)


def test_bad_input():
    _, gyr, acc, mag = recording(10)
    with pytest.raises(tactile.InputError, match="^acc:"):
        tactile.sense.madgwick(gyr, acc[:5])
    with pytest.raises(tactile.InputError, match="^mag:"):
        tactile.sense.madgwick(gyr, acc, mag[:, :2])
    gyr[4, 1] = np.nan
    with pytest.raises(tactile.InputError, match="^gyr: row 4"):
        tactile.sense.madgwick(gyr, acc)
    with pytest.raises(tactile.InputError, match="rate_hz"):
        tactile.sense.madgwick(acc, acc, rate_hz=0)
    with pytest.raises(tactile.InputError):
        tactile.sense.madgwick(acc, acc, variant="matlab")
