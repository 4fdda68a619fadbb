"""One PPO update in our C++ trainer and in SB3 2.2.1 on the same weights and the same rollout
batch: the losses, the (clipped) gradient and the new weights agree. One full-batch minibatch per
epoch, so neither side's shuffle order matters; several epochs exercise Adam and the ratio clip."""
import numpy as np
import pytest

import airpilot
from airpilot import _core
from support import import_or_skip

N_STEPS, OBS, ACT = 64, 3, 3


def linear_layers(policy, shared):
    """SB3's layers in our flat order: the policy (or shared) net, the value net, log_std."""
    if shared:
        trunk = [m for m in policy.features_extractor.trunk if hasattr(m, "weight")]
        return [trunk + [(policy.action_net, policy.value_net)]]
    pi = [m for m in policy.mlp_extractor.policy_net if hasattr(m, "weight")]
    vf = [m for m in policy.mlp_extractor.value_net if hasattr(m, "weight")]
    return [pi + [policy.action_net], vf + [policy.value_net]]


def flat(policy, shared, grad=False):
    """SB3's parameters (or their gradients) as our flat vector: per layer W (row-major, outputs x
    inputs, as torch stores it) then b; the shared net's output layer stacks means over value."""
    get = (lambda t: t.grad) if grad else (lambda t: t)
    parts = []
    for net in linear_layers(policy, shared):
        for layer in net:
            group = layer if isinstance(layer, tuple) else (layer,)
            parts.append(np.concatenate([get(m.weight).detach().numpy() for m in group]).ravel())
            parts.append(np.concatenate([get(m.bias).detach().numpy() for m in group]))
    parts.append(get(policy.log_std).detach().numpy())
    return np.concatenate(parts).astype(np.float32)


@pytest.mark.parametrize("shared, epochs", [(True, 1), (False, 3)])
def test_one_update_matches_sb3(shared, epochs):
    import_or_skip("stable_baselines3")
    import torch
    from airpilot import _sb3
    ppo = {"learning_rate": 3e-4, "n_steps": N_STEPS, "batch_size": N_STEPS, "n_epochs": epochs,
           "gamma": 0.99, "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.01,
           "vf_coef": 0.5, "max_grad_norm": 0.5, "normalize_advantage": True,
           "hidden_size": 16, "hidden_layers": 2, "shared_trunk": shared, "log_std_init": 0.0,
           "normalize_observations": False, "adam_eps": 1e-5, "seed": 3}
    vec = airpilot.make_vec_env(1)
    model = _sb3.make_ppo(vec, ppo)
    policy = model.policy
    with torch.no_grad():
        policy.log_std.copy_(torch.tensor([-0.5, 0.0, 0.3]))
    start = flat(policy, shared)
    sets = [f"ppo.{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in ppo.items()]
    assert start.size == _core.ppo_parameter_count(sets, OBS, ACT)

    rng = np.random.default_rng(7)
    obs = rng.normal(size=(N_STEPS, OBS)).astype(np.float32)
    actions = rng.normal(size=(N_STEPS, ACT)).astype(np.float32)
    with torch.no_grad():
        _, logp, _ = policy.evaluate_actions(torch.as_tensor(obs), torch.as_tensor(actions))
    # Old log-probabilities off the current ones, so ratios differ from 1 and some get clipped.
    old_logp = (logp.numpy() + rng.normal(scale=0.3, size=N_STEPS)).astype(np.float32)
    advantages = rng.normal(size=N_STEPS).astype(np.float32)
    returns = rng.normal(size=N_STEPS).astype(np.float32)
    values = rng.normal(size=N_STEPS).astype(np.float32)

    ours = _core.ppo_update(sets, OBS, ACT, 1, start, obs, actions, old_logp, advantages,
                            returns, values)

    rb = model.rollout_buffer
    rb.reset()
    rb.observations[:] = obs.reshape(N_STEPS, 1, OBS)
    rb.actions[:] = actions.reshape(N_STEPS, 1, ACT)
    rb.log_probs[:] = old_logp.reshape(N_STEPS, 1)
    rb.advantages[:] = advantages.reshape(N_STEPS, 1)
    rb.returns[:] = returns.reshape(N_STEPS, 1)
    rb.values[:] = values.reshape(N_STEPS, 1)
    rb.pos, rb.full = N_STEPS, True
    from stable_baselines3.common.logger import Logger
    # learn() would make one; train() alone needs one. Not configure(None, []): that makes a
    # /tmp/SB3-<time> folder even when it writes nothing.
    model.set_logger(Logger(folder=None, output_formats=[]))
    model.train()
    sb3 = model.logger.name_to_value

    assert 0 < ours["clip_fraction"] < 1  # the clip is exercised
    assert ours["clip_fraction"] == pytest.approx(sb3["train/clip_fraction"], abs=1e-6)
    for name, key in (("policy_loss", "policy_gradient_loss"), ("value_loss", "value_loss"),
                      ("entropy_loss", "entropy_loss"), ("loss", "loss"),
                      ("explained_variance", "explained_variance"), ("std", "std")):
        assert ours[name] == pytest.approx(sb3["train/" + key], rel=1e-4, abs=1e-6), name
    if epochs == 1:  # SB3 logs approx_kl over all epochs, ours over the last: alike for one
        assert ours["approx_kl"] == pytest.approx(sb3["train/approx_kl"], rel=1e-3, abs=1e-7)
    np.testing.assert_allclose(ours["gradient"], flat(policy, shared, grad=True), rtol=1e-3,
                               atol=1e-6)
    np.testing.assert_allclose(ours["parameters"], flat(policy, shared), rtol=1e-4, atol=1e-6)
    assert not np.allclose(ours["parameters"], start)  # the update moved the weights


@pytest.mark.parametrize("shared", [True, False])
def test_initial_action_starts_sb3s_policy_where_it_starts_ours(shared):
    import_or_skip("stable_baselines3")
    from airpilot import _sb3
    ppo = {"learning_rate": 3e-4, "n_steps": N_STEPS, "batch_size": N_STEPS, "n_epochs": 1,
           "gamma": 0.99, "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.0,
           "vf_coef": 0.5, "max_grad_norm": 0.5, "normalize_advantage": True,
           "hidden_size": 16, "hidden_layers": 2, "shared_trunk": shared, "log_std_init": 0.0,
           "normalize_observations": False, "adam_eps": 1e-5, "seed": 3,
           "initial_action": [-0.9, 0.5, 0.8]}
    model = _sb3.make_ppo(airpilot.make_vec_env(1), ppo)
    obs = np.random.default_rng(1).normal(scale=5.0, size=(8, OBS)).astype(np.float32)
    actions, _ = model.predict(obs, deterministic=True)
    # The head's weights are 0.01-scaled at init: the bias decides the first mean.
    np.testing.assert_allclose(actions, np.tile([-0.9, 0.5, 0.8], (8, 1)), atol=0.1)
