"""
FLOPs of one env step (`train(20, 256)`, Hopper-v4, paper networks) with and without what runs every
`diagnostics_interval` actor updates: the policy diagnostics' action-gradient pass and the stall readouts (issue 71:
Q over random actions, the actor subnets' spread, dead units), counted together and the readouts alone
(`torch.utils.flop_counter`): what `diagnostics_interval` costs. `python -m benchmarks.diagnostics_flops`
"""

import torch as th
from torch.utils.flop_counter import FlopCounterMode

import sb3_omnet.core.ensemble_sac as ensemble_sac
from sb3_omnet import REDQ, SAC20, OMNetSAC

th.set_num_threads(1)
for cls in (OMNetSAC, SAC20, REDQ):
    model = cls("MlpPolicy", "Hopper-v4", learning_starts=300, seed=0)
    model.learning_starts = 301
    model.learn(300)
    flops = {}
    readouts = ensemble_sac.readouts
    for label, interval, with_readouts in (("none", 0, True), ("all", 1, True), ("no readouts", 1, False)):
        model.diagnostics_interval = interval
        ensemble_sac.readouts = readouts if with_readouts else (lambda *args: {})  # type: ignore[assignment]
        model._n_updates = 0  # the actor update at step 20 is update index 0: due whenever interval >= 1
        with FlopCounterMode(display=False) as counter:
            model.train(20, 256)
        flops[label] = counter.get_total_flops()
    ensemble_sac.readouts = readouts
    extra, readout = flops["all"] - flops["none"], flops["all"] - flops["no readouts"]
    print(
        f"{cls.__name__}: env step {flops['none'] / 1e9:.3f} GFLOP, diagnostics +{extra / flops['none']:.2%} when due "
        f"(readouts alone +{readout / flops['none']:.2%}), +{extra / flops['none'] / 10:.2%} per env step at "
        f"diagnostics_interval=10 (readouts +{readout / flops['none'] / 10:.3%})"
    )
