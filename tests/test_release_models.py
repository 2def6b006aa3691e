"""Models saved by release 0.1.0 (tests/data/release_0.1.0, written by its make.py at that release's code) and by
0.2.0.dev0 before issues 71-73 (tests/data/release_0.2.0.dev0) load with today's code and act the same: the same
deterministic actions and every critic member's Q at fixed observations."""

import importlib
import importlib.util
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"
RELEASES = ("release_0.1.0", "release_0.2.0.dev0")


def _make(release: str):
    spec = importlib.util.spec_from_file_location(f"make_{release.replace('.', '_')}", DATA / release / "make.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


HERE = DATA / "release_0.1.0"
make = _make("release_0.1.0")


@pytest.mark.parametrize("release", RELEASES)
@pytest.mark.parametrize("name", sorted(make.MODELS))
def test_a_model_saved_by_an_earlier_release_loads_and_acts_the_same(release, name):
    maker = _make(release)
    expected = np.load(DATA / release / "expected.npz")
    model = maker.MODELS[name].load(DATA / release / f"{name}.zip", device="cpu")
    actions, q = maker.behaviour(model)
    np.testing.assert_allclose(actions, expected[f"{name}_actions"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(q, expected[f"{name}_q"], rtol=0, atol=1e-5)
    assert q.shape[0] == model.critic.n_members and np.ptp(q, axis=0).max() > 0  # the members differ


def test_the_saved_models_differ_from_a_fresh_model():
    """The comparison can fail: a model built anew with another seed acts otherwise."""
    expected = np.load(HERE / "expected.npz")
    fresh = make.MODELS["omnet"]("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[8, 8]), seed=1)
    actions, _ = make.behaviour(fresh)
    assert np.abs(actions - expected["omnet_actions"]).max() > 1e-3


@pytest.mark.parametrize(
    ("old", "new", "name"),
    [
        ("sb3_omnet.common.ensemble_sac", "sb3_omnet.core.ensemble_sac", "EnsembleSAC"),
        ("sb3_omnet.common.policies", "sb3_omnet.core.policies", "EnsembleSACPolicy"),
        ("sb3_omnet.common.masks", "sb3_omnet.core.masks", "SubnetMasks"),
        ("sb3_omnet.common.value_bias", "sb3_omnet.callbacks.value_bias", "ValueBiasCallback"),
        ("sb3_omnet.analysis.value_bias", "sb3_omnet.callbacks.value_bias", "ValueBiasCallback"),
        ("sb3_omnet.analysis.visitation", "sb3_omnet.callbacks.positions", "PositionRecorder"),
        ("sb3_omnet.core.callbacks", "sb3_omnet.callbacks.subnet_episodes", "SubnetEpisodeCallback"),
        ("sb3_omnet.common.wrappers", "sb3_omnet.envs.wrappers", "EpisodeObservationNoise"),
    ],
)
def test_the_old_module_names_forward_with_a_deprecation_warning(old, new, name):
    old_module, new_module = importlib.import_module(old), importlib.import_module(new)
    with pytest.warns(DeprecationWarning, match=f"{old} moved to {new} in sb3-omnet 0.2.0: import {name} from there"):
        assert getattr(old_module, name) is getattr(new_module, name)
    with pytest.raises(AttributeError):
        old_module.__wrapped__  # noqa: B018  (dunder names are not forwarded: tools probe them)
