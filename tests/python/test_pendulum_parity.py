"""scripts/pendulum_parity.py holds our PPO against SB3's by one config: the [ppo] table that
`airpilot train` resolves from experiments/configs/pendulum.toml and the script's overrides,
made into SB3's arguments by airpilot._sb3 (the mapping a sweep's SB3 runs use), gives an SB3 PPO
with the hyperparameters, network and optimiser of the script's own PPO("MlpPolicy", **ZOO); the
envs and the budget are the script's too."""
import importlib.util
import os
import tomllib

import airpilot
from airpilot import _core
from support import ROOT, import_or_skip


def load_script():
    spec = importlib.util.spec_from_file_location(
        "pendulum_parity", os.path.join(ROOT, "scripts", "pendulum_parity.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_our_ppo_trains_by_the_config_sb3_trains_by():
    import_or_skip("stable_baselines3")
    from stable_baselines3 import PPO
    from airpilot import _sb3
    script = load_script()
    overrides = dict(s.split("=", 1) for s in script.our_overrides())
    config = tomllib.loads(airpilot.resolve_config(script.OUR_CONFIG, overrides))
    assert config["train"]["env"] == "pendulum"
    assert config["train"]["timesteps"] == script.STEPS
    assert config["pendulum"]["num_envs"] == script.N_ENVS
    ppo = config["ppo"]

    venv = airpilot.make_vec_env(script.N_ENVS, env="pendulum", seed=0)
    ours = _sb3.make_ppo(venv, ppo)
    sb3 = PPO("MlpPolicy", venv, seed=0, device="cpu", verbose=0, **script.ZOO)
    for name in ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "ent_coef",
                 "vf_coef", "max_grad_norm", "normalize_advantage"):
        assert getattr(ours, name) == getattr(sb3, name), name
    assert ours.lr_schedule(1.0) == sb3.lr_schedule(1.0) == script.ZOO["learning_rate"]
    assert ours.lr_schedule(0.0) == sb3.lr_schedule(0.0)  # constant, both
    assert ours.clip_range(0.5) == sb3.clip_range(0.5) == script.ZOO["clip_range"]
    # The same network (separate 64-64 tanh policy and value nets), log std and Adam.
    assert str(ours.policy) == str(sb3.policy)
    assert ours.policy.log_std.tolist() == sb3.policy.log_std.tolist() == [0.0]
    assert (ours.policy.optimizer.defaults["eps"] == sb3.policy.optimizer.defaults["eps"]
            == 1e-5)
    assert ours.policy.action_net.bias.tolist() == [0.0]
    count = sum(p.numel() for p in sb3.policy.parameters())
    assert count == _core.ppo_parameter_count(
        [f"ppo.{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in ppo.items()
         if k != "initial_action"], 3, 1)
    assert not ppo["normalize_observations"]
