"""
A sweep's grid: algorithms x envs x seeds x hyperparameter axes, expanded into :class:`Trial` s. A grid file::

    folder: sweeps/sparsity            # where the runs go (``-f`` overrides)
    n_timesteps: 300000                # every trial's budget (default: the hyperparameter file's)
    envs: [Hopper-v4, Walker2d-v4]
    seeds: 10                          # 0 .. 9, or a list
    train_args: "--eval-freq 5000 --eval-episodes 10 --save-freq 25000"
    experiments:                       # each one is expanded on its own; keys above are their defaults
      - algos: [omnet, sac20]
      - algos: [omnet]
        label: "omnet-sparsity{sparsity}"
        axes: {policy_kwargs.sparsity: [0.1, 0.3, 0.7, 0.9]}
        hyperparams: {learning_starts: 5000}

``axes`` are swept (their product), ``hyperparams`` are fixed (an experiment's are added to the grid's); both
name constructor arguments or, with a ``policy_kwargs.`` prefix, policy kwargs, which are merged into the
algorithm's preset policy kwargs for that env.
A trial's run lives in ``<folder>/<label>/<algo>/<env>_<seed + 1>``: rl_zoo3's log layout with ``<folder>/<label>``
as the log folder (rl_zoo3's experiment ids start at 1).
"""

import itertools
import shlex
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import yaml

import sb3_omnet
from sb3_omnet.common.validation import is_int
from sb3_omnet.presets import PresetFallbackWarning, fallback_message, load_hyperparams_file, preset_entry

GRIDS_DIR = Path(__file__).parent.parent / "grids"
GRID_KEYS = {"folder", "n_timesteps", "envs", "seeds", "train_args", "experiments", "algos", "axes", "hyperparams", "label"}
EXPERIMENT_KEYS = {"algos", "envs", "seeds", "n_timesteps", "train_args", "axes", "hyperparams", "label"}


class GridError(ValueError):
    """A grid file or sweep flag that cannot be expanded: the message names the key and the problem."""


@dataclass(frozen=True)
class Trial:
    """
    One training run of a sweep.

    :param label: the run group (``<folder>/<label>`` is its rl_zoo3 log folder)
    :param algo: key of ``sb3_omnet.ALGORITHMS``
    :param env: gymnasium env id
    :param seed: random seed
    :param n_timesteps: env steps (``-n``); 0: the hyperparameter file's
    :param hyperparams: ``-params`` entries (``name:python-literal``)
    :param train_args: further ``sb3-omnet train`` arguments
    """

    label: str
    algo: str
    env: str
    seed: int
    n_timesteps: int
    hyperparams: tuple[str, ...]
    train_args: tuple[str, ...]

    @property
    def name(self) -> str:
        """:return: the run folder relative to the sweep folder"""
        return f"{self.label}/{self.algo}/{self.env}_{self.seed + 1}"

    def train_argv(self, folder: str | Path) -> list[str]:
        """:return: the ``sb3-omnet train`` arguments of a fresh run of this trial in sweep folder ``folder``"""
        argv = [
            "--algo",
            self.algo,
            "--env",
            self.env,
            "--seed",
            str(self.seed),
            "--run-folder",
            str(Path(folder) / self.name),
        ]
        argv += ["-f", str(Path(folder) / self.label)]
        if self.n_timesteps:
            argv += ["-n", str(self.n_timesteps)]
        if self.hyperparams:
            argv += ["-params", *self.hyperparams]
        return argv + list(self.train_args)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "Trial":
        """The inverse of :meth:`to_dict`, also for its JSON form (lists for tuples)."""
        fields: dict[str, Any] = {key: tuple(value) if isinstance(value, list) else value for key, value in data.items()}
        return cls(**fields)


def _as_list(value: Any, key: str) -> list:
    values = value if isinstance(value, list) else [value]
    if not values:
        raise GridError(f"{key}: empty list")
    return values


def _seeds(value: Any) -> list[int]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise GridError(f"seeds: {value} (an int is the number of seeds: use >= 1)")
        return list(range(value))
    seeds = _as_list(value, "seeds")
    if not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds) or len(set(seeds)) != len(seeds):
        raise GridError(f"seeds: {value!r} (use a number of seeds or a list of distinct ints >= 0)")
    return seeds


def _hyperparams(algo: str, env: str, settings: dict[str, Any]) -> tuple[str, ...]:
    """Render settings as ``-params`` entries, policy kwargs merged into the preset ones of (algo, env)."""
    from sb3_omnet.zoo.algos import accepted_hyperparameters

    allowed = accepted_hyperparameters(algo)
    policy_kwargs: dict[str, Any] = {}
    plain: dict[str, Any] = {}
    for key, value in settings.items():
        if key.startswith("policy_kwargs."):
            policy_kwargs[key.split(".", 1)[1]] = value
        elif key not in allowed:
            raise GridError(f"hyperparameter {key!r} is not accepted by {algo} (allowed: {', '.join(sorted(allowed))})")
        else:
            plain[key] = value
    if policy_kwargs:
        found, fell_back = preset_entry(load_hyperparams_file(algo), env)
        if fell_back:
            warnings.warn(fallback_message(algo, env, f"{algo}.yml"), PresetFallbackWarning, stacklevel=2)
        preset = (found or {}).get("policy_kwargs", {})
        if isinstance(preset, str):
            preset = eval(preset, {"__builtins__": {}}, {"dict": dict})
        plain["policy_kwargs"] = {**preset, **policy_kwargs}
    return tuple(f"{key}:{value!r}" for key, value in plain.items())


def _label(template: str | None, algo: str, axes: dict[str, Any]) -> str:
    short = {key.split(".")[-1]: value for key, value in axes.items()}
    if template is None:
        return algo + "".join(f"-{key}{value}" for key, value in short.items())
    try:
        label = template.format(algo=algo, **short)
    except (KeyError, IndexError, ValueError) as error:
        raise GridError(f"label {template!r}: cannot fill it in ({error!r}); its fields: algo, {', '.join(short)}") from None
    if not label or "/" in label or label.startswith("."):
        raise GridError(f"label {label!r}: must be a non-empty folder name without '/'")
    return label


def expand(grid: dict[str, Any]) -> list[Trial]:
    """
    :param grid: a parsed grid (see the module docstring)
    :return: its trials, in a stable order (seed-major, so early results cover every configuration)
    """
    if not isinstance(grid, dict):
        raise GridError("a grid is a mapping of keys (folder, envs, seeds, experiments, ...)")
    unknown = set(grid) - GRID_KEYS
    if unknown:
        raise GridError(f"unknown grid key(s) {sorted(unknown)} (allowed: {', '.join(sorted(GRID_KEYS))})")
    experiments = grid.get("experiments", [{}])
    if not isinstance(experiments, list) or not experiments:
        raise GridError("experiments: a non-empty list of mappings")
    trials: list[Trial] = []
    for number, experiment in enumerate(experiments):
        if not isinstance(experiment, dict) or set(experiment) - EXPERIMENT_KEYS:
            extra = sorted(set(experiment) - EXPERIMENT_KEYS) if isinstance(experiment, dict) else experiment
            raise GridError(f"experiments[{number}]: unknown key(s) {extra} (allowed: {', '.join(sorted(EXPERIMENT_KEYS))})")
        merged = {key: grid[key] for key in EXPERIMENT_KEYS if key in grid} | experiment
        if isinstance(grid.get("hyperparams"), dict) and isinstance(experiment.get("hyperparams"), dict):
            merged["hyperparams"] = grid["hyperparams"] | experiment["hyperparams"]  # the experiment's add to the grid's
        trials += _expand_experiment(merged, f"experiments[{number}]")
    names = [t.name for t in trials]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise GridError(f"two trials share the run folder {duplicates[0]}: give the experiments distinct labels")
    return sorted(trials, key=lambda t: (t.seed, names.index(t.name)))


def _expand_experiment(experiment: dict[str, Any], where: str) -> list[Trial]:
    algos = [str(a) for a in _as_list(experiment.get("algos"), f"{where}.algos")] if "algos" in experiment else []
    if not algos:
        raise GridError(f"{where}: no algos")
    for algo in algos:
        if algo not in sb3_omnet.ALGORITHMS:
            raise GridError(f"{where}: unknown algorithm {algo!r} (allowed: {', '.join(sb3_omnet.ALGORITHMS)})")
    envs = [str(e) for e in _as_list(experiment.get("envs"), f"{where}.envs")] if "envs" in experiment else []
    if not envs:
        raise GridError(f"{where}: no envs")
    for env in envs:
        if env not in gym.registry:
            raise GridError(f"{where}: unknown environment {env!r}: not a registered gymnasium id")
    seeds = _seeds(experiment.get("seeds", 1))
    n_timesteps = experiment.get("n_timesteps", 0)
    if not is_int(n_timesteps) or n_timesteps < 0:
        raise GridError(f"{where}.n_timesteps: {n_timesteps!r} (use an int >= 1)")
    train_args = experiment.get("train_args", [])
    train_args = shlex.split(train_args) if isinstance(train_args, str) else [str(a) for a in train_args]
    for reserved in ("--algo", "--env", "--seed", "-f", "--log-folder", "-n", "--n-timesteps", "-params", "--run-folder"):
        if reserved in train_args:
            raise GridError(f"{where}.train_args: {reserved} is set by the grid itself")
    axes = experiment.get("axes") or {}
    fixed = experiment.get("hyperparams") or {}
    if not isinstance(axes, dict) or not isinstance(fixed, dict):
        raise GridError(f"{where}: axes and hyperparams are mappings of name -> value(s)")
    names = list(axes)
    trials = []
    for values in itertools.product(*(_as_list(axes[n], f"{where}.axes.{n}") for n in names)):
        point = dict(zip(names, values))
        for algo, env, seed in itertools.product(algos, envs, seeds):
            params = _hyperparams(algo, env, {**fixed, **point})
            label = _label(experiment.get("label"), algo, point)
            trials.append(Trial(label, algo, env, seed, n_timesteps, params, tuple(train_args)))
    return trials


def load_grid(path_or_name: str | Path) -> dict[str, Any]:
    """
    :param path_or_name: a grid file, or the name of one shipped with the package (``sb3-omnet sweep main``)
    :return: the parsed grid
    """
    path = Path(path_or_name)
    if not path.is_file():
        shipped = GRIDS_DIR / f"{path_or_name}.yml"
        if not shipped.is_file():
            known = ", ".join(sorted(p.stem for p in GRIDS_DIR.glob("*.yml")))
            raise GridError(f"{path_or_name}: no such grid file, nor a shipped grid (shipped: {known})")
        path = shipped
    try:
        with open(path) as file:
            grid = yaml.safe_load(file)
    except yaml.YAMLError as error:
        raise GridError(f"malformed grid file {path}: {error}") from None
    if not isinstance(grid, dict):
        raise GridError(f"grid file {path}: expected a mapping (folder, envs, seeds, experiments, ...)")
    return grid
