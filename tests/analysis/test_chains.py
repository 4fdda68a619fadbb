"""analysis/chains.py: the runs of a seed that share a training become one row of its chain."""
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import chains as C  # noqa: E402


def test_the_runs_of_a_seed_are_one_row_over_the_union_of_their_steps():
    steps, values = C.seed_curves({
        # Seed 1: the 2-step run's values differ from the longer run's (an SB3 run that trained
        # alone): the longest run's are taken where they overlap.
        1: [([10, 20], [9.0, 9.0]), ([10, 20, 30], [1.0, 2.0, 3.0])],
        0: [([10], [0.5])],
    })
    np.testing.assert_array_equal(steps, [10, 20, 30])
    np.testing.assert_array_equal(values[0], [0.5, np.nan, np.nan])
    np.testing.assert_array_equal(values[1], [1.0, 2.0, 3.0])


def test_what_the_training_does_not_depend_on():
    for key in ("run.seed", "run.controller", "evaluation.targets", "render.fps", "train.timesteps",
                "train.checkpoint_interval"):
        assert not C.trains(key), key
    for key in ("train.learner", "train.eval_interval", "disturbances.wind_speed_max",
                "reward.variant", "runner.x"):
        assert C.trains(key), key
