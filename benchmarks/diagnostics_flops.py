"""
FLOPs of one env step (`train(20, 256)`, Hopper-v4, paper networks) with and without the policy diagnostics'
action-gradient pass (`torch.utils.flop_counter`): what `diagnostics_interval` costs. `python -m benchmarks.diagnostics_flops`
"""

import torch as th
from torch.utils.flop_counter import FlopCounterMode

from sb3_omnet import REDQ, SAC20, OMNetSAC

th.set_num_threads(1)
for cls in (OMNetSAC, SAC20, REDQ):
    model = cls("MlpPolicy", "Hopper-v4", learning_starts=300, seed=0)
    model.learning_starts = 301
    model.learn(300)
    flops = {}
    for interval in (0, 1):
        model.diagnostics_interval = interval
        model._n_updates = 0  # the actor update at step 20 is update index 0: due whenever interval >= 1
        with FlopCounterMode(display=False) as counter:
            model.train(20, 256)
        flops[interval] = counter.get_total_flops()
    extra = flops[1] - flops[0]
    print(
        f"{cls.__name__}: env step {flops[0] / 1e9:.3f} GFLOP, diagnostics pass +{extra / flops[0]:.2%} when due, "
        f"+{extra / flops[0] / 10:.2%} per env step at diagnostics_interval=10"
    )
