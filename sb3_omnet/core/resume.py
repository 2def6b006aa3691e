"""
Loading a saved model with changed hyperparameters (``OMNetSAC.load(path, **kwargs)``, ``sb3-omnet train --resume
... -params``): each changed key takes effect in the loaded model, or the load stops with one line naming the key and
why it cannot. A key given with the saved value is no change (rl_zoo3 passes the whole preset on every resume).

- a paper's name (``n_updated_subnets``, ``n_target_critics``) is mapped to the core's attribute;
- ``ent_coef``: a number replaces a learned coefficient (its optimizer is dropped), ``"auto"`` / ``"auto_<init>"``
  starts learning one from its initial value with a fresh optimizer;
- every other constructor argument read while training (``learning_rate``, ``gradient_steps``, ``policy_delay``,
  ``target_entropy``, ``masked_updates``, ...) is set before SB3 rebuilds the model around the saved weights;
- what builds the networks or the replay buffer (:data:`FIXED_ON_LOAD`) is refused.
"""

import inspect
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.type_aliases import TrainFreq, TrainFrequencyUnit

#: keys SB3's ``load`` takes on every load, not hyperparameters of the run
NOT_HYPERPARAMETERS = ("seed", "tensorboard_log", "verbose", "device")
_BUFFER = "the replay buffer is loaded as it was saved"
#: hyperparameters a saved model cannot change, and why
FIXED_ON_LOAD = {
    "policy_kwargs": "they build the saved model's networks (train a new model to change them)",
    "buffer_size": _BUFFER,
    "replay_buffer_class": _BUFFER,
    "replay_buffer_kwargs": _BUFFER,
    "optimize_memory_usage": _BUFFER,
    "n_steps": _BUFFER,
    "use_sde": "it builds the saved model's actor",
    "check_env_nan": "it wraps the env a model is built with (wrap the env given to load in VecCheckNan instead)",
}


def hyperparameter_names(cls: type[BaseAlgorithm]) -> set[str]:
    """:return: every constructor argument of ``cls`` and of the classes its ``**kwargs`` reach"""
    names: set[str] = set()
    for klass in cls.__mro__:
        if "__init__" not in klass.__dict__ or not issubclass(klass, BaseAlgorithm):
            continue
        parameters = inspect.signature(klass.__dict__["__init__"]).parameters.values()
        names |= {p.name for p in parameters if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)}
        if not any(p.kind == p.VAR_KEYWORD for p in parameters):
            break
    return names - {"self", "policy", "env", "_init_setup_model"}


def same(a: Any, b: Any) -> bool:
    """
    Whether a given value equals the saved one: numbers by value, arrays element-wise, schedules (SB3's
    ``ConstantSchedule``, rl_zoo3's linear ones) by their values at progress 1, 0.5 and 0.
    """
    try:
        if callable(a) or callable(b):
            return callable(a) and callable(b) and all(same(a(p), b(p)) for p in (1.0, 0.5, 0.0))
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            return bool(np.array_equal(a, b))
        return bool(a == b)
    except (TypeError, ValueError):
        return False


def _as_saved(key: str, value: Any, data: dict[str, Any]) -> Any:
    """A given value in the form SB3 saves it: ``target_entropy="auto"`` resolved, ``train_freq`` as a TrainFreq."""
    if key == "target_entropy" and value == "auto" and "action_space" in data:
        return float(-np.prod(data["action_space"].shape).astype(np.float32))
    if key == "train_freq" and not isinstance(value, TrainFreq):
        frequency, unit = (value, "step") if isinstance(value, int) else value
        return TrainFreq(frequency, TrainFrequencyUnit(unit))
    return value


def _changed_policy_kwargs(saved: dict[str, Any] | None, given: dict[str, Any] | None) -> list[str]:
    saved = saved or {}
    return sorted(k for k, v in (given or {}).items() if k not in saved or not same(saved[k], v))


def check_policy_kwargs(cls: type[BaseAlgorithm], saved: dict[str, Any] | None, given: dict[str, Any] | None) -> None:
    """:raise ValueError: naming the ``policy_kwargs`` keys given with values other than the saved model's"""
    changed = _changed_policy_kwargs(saved, given)
    if changed:
        values = ", ".join(f"{k}={(saved or {}).get(k, '(unset)')!r} -> {(given or {})[k]!r}" for k in changed)
        why = FIXED_ON_LOAD["policy_kwargs"]
        raise ValueError(f"policy_kwargs cannot change on resume of a saved {cls.__name__} ({values}): {why}")


def plan_load(
    cls: type[BaseAlgorithm], data: dict[str, Any], kwargs: dict[str, Any]
) -> tuple[dict[str, Any], dict[str, Any], dict[str, tuple[Any, Any]]]:
    """
    Sort the keyword arguments of a load into what SB3's ``load`` sets, what is applied after it, and the changes.

    :param cls: the algorithm loading
    :param data: the saved model's attributes (SB3's ``load_from_zip_file``)
    :param kwargs: the keyword arguments given to ``load``
    :return: the arguments for SB3's ``load``, the changes to apply after it (``ent_coef``), and every change as
        ``{attribute: (saved, given)}``
    :raise ValueError: one line naming a key that is unknown, fixed by the algorithm, or cannot change on load
    """
    fixed_by_cls: tuple[str, ...] = getattr(cls, "fixed_arguments", ())
    aliases: dict[str, str] = getattr(cls, "aliases", {})
    names = hyperparameter_names(cls)
    for_sb3: dict[str, Any] = {}
    after: dict[str, Any] = {}
    changes: dict[str, tuple[Any, Any]] = {}
    for key, value in kwargs.items():
        if key in NOT_HYPERPARAMETERS:
            for_sb3[key] = value
            continue
        if key in fixed_by_cls:
            raise ValueError(f"{key} is fixed by {cls.__name__}")
        if key not in names:
            raise ValueError(f"{key} is not a hyperparameter of {cls.__name__}, so it cannot change on resume")
        attribute = aliases.get(key, key)
        if key == "policy_kwargs":
            check_policy_kwargs(cls, data.get("policy_kwargs"), value)
            continue
        saved = data.get(attribute)
        if attribute in data and same(saved, _as_saved(attribute, value, data)):
            continue
        if key in FIXED_ON_LOAD:
            why = FIXED_ON_LOAD[key]
            raise ValueError(f"{key} cannot change on resume of a saved {cls.__name__} ({saved!r} -> {value!r}): {why}")
        changes[attribute] = (saved, value)
        (after if attribute == "ent_coef" else for_sb3)[attribute] = value
    return for_sb3, after, changes


def set_ent_coef(model: Any, value: str | float) -> None:
    """
    Give a loaded SAC-family model a new entropy coefficient, as SB3's SAC sets one up: a number fixes it,
    ``"auto"`` or ``"auto_<init>"`` learns it from that initial value (1.0 for ``"auto"``) with a fresh Adam.
    """
    model.ent_coef = value
    if isinstance(value, str):
        initial = float(value.split("_")[1]) if "_" in value else 1.0
        model.log_ent_coef = th.log(th.ones(1, device=model.device) * initial).requires_grad_(True)
        model.ent_coef_optimizer = th.optim.Adam([model.log_ent_coef], lr=model.lr_schedule(1))
        model._initial_log_ent_coef = model.log_ent_coef.detach().clone()  # where reset_networks starts it again
    else:
        model.log_ent_coef, model.ent_coef_optimizer, model._initial_log_ent_coef = None, None, None
        model.ent_coef_tensor = th.tensor(float(value), device=model.device)


def apply_after(model: Any, after: dict[str, Any]) -> None:
    """Apply what :func:`plan_load` left for after SB3's ``load``."""
    if "ent_coef" in after:
        if not hasattr(model, "ent_coef_tensor") and not hasattr(model, "log_ent_coef"):
            raise ValueError(f"ent_coef is not a hyperparameter of {type(model).__name__}")
        set_ent_coef(model, after["ent_coef"])
