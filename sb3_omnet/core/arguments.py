"""
The argument checks of :class:`~sb3_omnet.core.ensemble_sac.EnsembleSAC`: each bad constructor argument (or a space
SAC cannot use) raises one ``ValueError`` that names it, the value given and what is allowed, before SB3 would assert.
"""

from typing import Any

import numpy as np
from gymnasium import spaces

from sb3_omnet.common.validation import check, check_int, is_int
from sb3_omnet.core.policies import check_observation_space


def check_spaces(algorithm: str, observation_space: spaces.Space, action_space: spaces.Space) -> None:
    """Raise ``ValueError`` naming the space an ensemble SAC algorithm cannot use, and what it needs."""
    if not isinstance(action_space, spaces.Box):
        raise ValueError(f"action_space={action_space} is not supported by {algorithm}: it needs a gymnasium Box space")
    try:
        check_observation_space(observation_space)
    except ValueError as error:
        raise ValueError(f"{error} (by {algorithm})") from None
    if not (np.all(np.isfinite(action_space.low)) and np.all(np.isfinite(action_space.high))):
        raise ValueError(f"action_space={action_space} is not supported by {algorithm}: SAC needs finite action bounds")


def check_members(model: Any, n_members: int, masked: bool) -> None:
    """
    Raise ``ValueError`` where the built critic does not fit the algorithm: a member count other than the one it is
    defined with (``required_n_members``), or more updated or target members than the critic has.
    """
    required = model.required_n_members
    if required is not None and n_members != required:
        raise ValueError(f"n_critics={n_members} is not allowed: {type(model).__name__} is defined with {required} critic(s)")
    members = "subnets" if masked else "critics"
    for name in ("n_updated_members", "n_target_members"):
        value = getattr(model, name)
        check(value is None or value <= n_members, name, value, f"the critic has {n_members} {members} (use <= {n_members})")


def take_aliases(algorithm: str, aliases: dict[str, str], given: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """
    The core's arguments with a paper's names resolved: an alias given (not ``None``) stands for its core name.

    :param algorithm: the class, for the error
    :param aliases: alias -> core name
    :param given: what the constructor received, aliases (``None``: not given) and core names
    :param defaults: each core name's default, to tell a core name the caller gave from one left as it was
    :return: core name -> value, for every core name in ``aliases``
    :raise ValueError: when an alias and its core name are both given, with different values
    """
    resolved = {name: given[name] for name in aliases.values()}
    for alias, name in aliases.items():
        if given[alias] is None:
            continue
        if resolved[name] != defaults[name] and resolved[name] != given[alias]:
            raise ValueError(f"{alias}={given[alias]!r} and {name}={resolved[name]!r} given to {algorithm}: {alias} is the "
                             f"paper's name of {name}, give one of them")  # fmt: skip
        resolved[name] = given[alias]
    return resolved


def check_algorithm_args(args: dict[str, Any]) -> None:
    """Raise ``ValueError`` naming the first constructor argument of :class:`EnsembleSAC` that is out of range."""
    lr = args["learning_rate"]
    check(callable(lr) or (_is_number(lr) and lr > 0), "learning_rate", lr, "use a number > 0 or a schedule")
    for name in ("buffer_size", "batch_size", "policy_delay", "target_update_interval"):
        check_int(name, args[name])
    check_int("learning_starts", args["learning_starts"], low=0)
    gs = args["gradient_steps"]
    check(is_int(gs) and gs >= -1, "gradient_steps", gs, "use an int >= 0, or -1 (one per env step collected)")
    tau = args["tau"]
    check(_is_number(tau) and 0 <= tau <= 1, "tau", tau, "use a number with 0 <= tau <= 1 (0: a fixed target, as in SB3)")
    check(_is_number(args["gamma"]) and 0 <= args["gamma"] <= 1, "gamma", args["gamma"], "use a number with 0 <= gamma <= 1")
    for name in ("n_updated_members", "n_target_members"):
        value = args[name]
        check(value is None or (is_int(value) and value >= 1), name, value, "use an int >= 1, or None for all members")
    reduction = args["actor_q_reduction"]
    check(reduction in ("mean", "min"), "actor_q_reduction", reduction, "use 'mean' or 'min'")
    order = args["actor_update"]
    check(order in ("with_critic", "after_critic"), "actor_update", order, "use 'with_critic' or 'after_critic'")
    interval = args["diagnostics_interval"]
    check(is_int(interval) and interval >= 0, "diagnostics_interval", interval, "use an int >= 0 (0: never)")
    check(isinstance(args["masked_updates"], bool), "masked_updates", args["masked_updates"], "use True or False")
    check(args["on_nonfinite"] in ("raise", "skip"), "on_nonfinite", args["on_nonfinite"], "use 'raise' or 'skip'")
    check(isinstance(args["check_env_nan"], bool), "check_env_nan", args["check_env_nan"], "use True or False")
    ent = args["ent_coef"]
    check(_valid_ent_coef(ent), "ent_coef", ent, "use 'auto', 'auto_<initial value > 0>' or a number >= 0")
    policy_kwargs = args["policy_kwargs"]
    check(policy_kwargs is None or isinstance(policy_kwargs, dict), "policy_kwargs", policy_kwargs, "use a dict or None")
    check(isinstance(args["use_sde"], bool), "use_sde", args["use_sde"], "use True or False")
    sde = (policy_kwargs or {}).get("use_sde", args["use_sde"])  # SB3's algorithms set it from their own use_sde
    check(sde == args["use_sde"], "policy_kwargs use_sde", sde, f"pass use_sde to the algorithm (it has {args['use_sde']})")
    freq = args["sde_sample_freq"]
    check(is_int(freq) and freq >= -1, "sde_sample_freq", freq, "use an int >= 1, or -1 or 0 (once per rollout)")
    check(isinstance(args["use_sde_at_warmup"], bool), "use_sde_at_warmup", args["use_sde_at_warmup"], "use True or False")
    target = args["target_entropy"]
    check(target == "auto" or _is_number(target), "target_entropy", target, "use 'auto' or a number")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool) and np.isfinite(value)


def _valid_ent_coef(value: Any) -> bool:
    if isinstance(value, str):
        if value == "auto":
            return True
        if not value.startswith("auto_"):
            return False
        try:
            return float(value[5:]) > 0
        except ValueError:
            return False
    return _is_number(value) and value >= 0
