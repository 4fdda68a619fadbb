"""Stable-Baselines3 from a run's config: the [ppo] keys -> SB3 PPO's arguments, the paper's
shared trunk as SB3's shared features extractor, and a PPO that files each update's statistics.

Mapping (SB3 2.2.1): learning_rate, n_steps, batch_size, n_epochs, gamma, gae_lambda, clip_range,
ent_coef, vf_coef, max_grad_norm, normalize_advantage and seed are SB3's own names; log_std_init
and adam_eps go to policy_kwargs (SB3 passes eps=1e-5 to Adam by default, as our PPO does);
hidden_size x hidden_layers tanh layers are, with shared_trunk = true, one trunk shared by the
policy and value heads (a features extractor with share_features_extractor=True and empty
net_arch heads: SB3 2.x has no shared layers in net_arch itself), and with shared_trunk = false
net_arch = dict(pi=[h] * n, vf=[h] * n), SB3's default layout; normalize_observations = true wraps
the env in VecNormalize(norm_obs=True, norm_reward=False, clip_obs=10, epsilon=1e-8);
initial_action becomes the starting bias of SB3's action_net, as it is our action head's.
"""

import torch
from torch import nn

from stable_baselines3 import PPO
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from stable_baselines3.common.vec_env import VecNormalize


class SharedTrunk(BaseFeaturesExtractor):
    """hidden_layers x (Linear(hidden_size), Tanh), shared by the policy and the value heads."""

    def __init__(self, observation_space, hidden_size=64, hidden_layers=2):
        super().__init__(observation_space, features_dim=hidden_size)
        layers, width = [], observation_space.shape[0]
        for _ in range(hidden_layers):
            layers += [nn.Linear(width, hidden_size), nn.Tanh()]
            width = hidden_size
        self.trunk = nn.Sequential(*layers)

    def forward(self, observations):
        return self.trunk(observations)


def policy_kwargs(ppo):
    h, n = int(ppo["hidden_size"]), int(ppo["hidden_layers"])
    kwargs = {"activation_fn": nn.Tanh, "log_std_init": float(ppo["log_std_init"]),
              "optimizer_kwargs": {"eps": float(ppo["adam_eps"])}}
    if ppo["shared_trunk"]:
        kwargs.update(features_extractor_class=SharedTrunk,
                      features_extractor_kwargs={"hidden_size": h, "hidden_layers": n},
                      share_features_extractor=True, net_arch={"pi": [], "vf": []})
    else:
        kwargs["net_arch"] = {"pi": [h] * n, "vf": [h] * n}
    return kwargs


def ppo_arguments(ppo):
    """SB3 PPO's keyword arguments for the [ppo] table of a resolved config."""
    names = ("learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda",
             "clip_range", "ent_coef", "vf_coef", "max_grad_norm", "normalize_advantage", "seed")
    args = {name: ppo[name] for name in names}
    args["policy_kwargs"] = policy_kwargs(ppo)
    return args


def wrap_env(vec_env, ppo):
    if ppo["normalize_observations"]:
        return VecNormalize(vec_env, norm_obs=True, norm_reward=False, clip_obs=10.0,
                            epsilon=1e-8, gamma=float(ppo["gamma"]))
    return vec_env


class RecordingPPO(PPO):
    """SB3's PPO, calling on_update(stats) after every update with the values SB3 logs (our
    PpoStats' names: policy_loss, value_loss, entropy_loss, loss, approx_kl, clip_fraction,
    explained_variance, std; SB3 logs no gradient norm)."""

    on_update = None

    def _excluded_save_params(self):
        return super()._excluded_save_params() + ["on_update"]  # a closure over the run

    def train(self):
        super().train()
        if self.on_update is None:
            return
        v = self.logger.name_to_value
        stats = {"timesteps": self.num_timesteps}
        for ours, sb3 in (("policy_loss", "policy_gradient_loss"), ("value_loss", "value_loss"),
                          ("entropy_loss", "entropy_loss"), ("loss", "loss"),
                          ("approx_kl", "approx_kl"), ("clip_fraction", "clip_fraction"),
                          ("explained_variance", "explained_variance"), ("std", "std")):
            if "train/" + sb3 in v:
                stats[ours] = float(v["train/" + sb3])
        self.on_update(stats)


def make_ppo(env, ppo, threads=1):
    torch.set_num_threads(max(1, int(threads)))
    model = RecordingPPO("MlpPolicy", env, device="cpu", verbose=0, **ppo_arguments(ppo))
    # SB3's default logger makes a folder /tmp/SB3-<time> at every learn(), even when it writes
    # nothing; ours keeps the values (on_update reads them) and writes nowhere.
    model.set_logger(Logger(folder=None, output_formats=[]))
    initial = [float(x) for x in ppo.get("initial_action", [0.0, 0.0, 0.0])]
    bias = model.policy.action_net.bias
    with torch.no_grad():
        n = min(3, bias.shape[0])
        bias[:n] = torch.tensor(initial[:n], dtype=bias.dtype)
    return model


def deterministic_policy(model, env):
    """observations (n, obs) -> SB3's deterministic actions, normalised as in training."""
    def policy(observations):
        if isinstance(env, VecNormalize):
            observations = env.normalize_obs(observations)
        actions, _ = model.predict(observations, deterministic=True)
        return actions
    return policy
