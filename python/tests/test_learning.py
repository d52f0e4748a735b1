"""Learning really happens: a cross-entropy search over a linear policy (per wheel, a
torque share proportional to the yaw-rate error, plus an offset) trained on a few episodes
of yawlab/YawControl-v0 beats the passive car on held-out ones; one over a linear steering
law learns to drive yawlab/LaneChange-v0 through the cones."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import yawlab  # noqa: F401  (registers the environments)

TRAIN_SEEDS = (1, 2, 3, 4, 5, 6)
HELD_OUT_SEEDS = tuple(range(100, 112))


def episode_return(env: gym.Env, weights: np.ndarray, seed: int) -> tuple:
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        error = obs[1] - obs[2]  # yaw rate - its reference, rad/s
        action = np.clip(weights[:, 0] * error + weights[:, 1], -1.0, 1.0).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total, terminated


def test_a_cross_entropy_search_beats_the_passive_car():
    # The sine with dwell at the standard's single-run amplitude (6.5 A): the hard case.
    env = gym.make(
        "yawlab/YawControl-v0",
        maneuvers=("lane_change", "sine_with_dwell"),
        speed_kmh=(70.0, 100.0),
        mu=(0.4, 1.0),
        amplitude_factor=(6.5, 6.5),
    )
    rng = np.random.default_rng(0)
    mean, std = np.zeros(8), np.full(8, 2.0)
    for _ in range(10):
        population = mean + std * rng.standard_normal((16, 8))
        scores = [
            np.mean([episode_return(env, w.reshape(4, 2), s)[0] for s in TRAIN_SEEDS])
            for w in population
        ]
        elite = population[np.argsort(scores)[-4:]]
        mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.1
    learned = [episode_return(env, mean.reshape(4, 2), s) for s in HELD_OUT_SEEDS]
    passive = [episode_return(env, np.zeros((4, 2)), s) for s in HELD_OUT_SEEDS]
    learned_return = np.mean([r for r, _ in learned])
    passive_return = np.mean([r for r, _ in passive])
    # At least a quarter of the passive car's cost saved on episodes it never saw, and no
    # more spins or excursions off the course.
    assert learned_return > passive_return + 0.25 * abs(passive_return), (
        learned_return,
        passive_return,
    )
    assert sum(t for _, t in learned) <= sum(t for _, t in passive)


def lane_change_return(env: gym.Env, weights: np.ndarray, seed: int) -> tuple:
    """A linear steering law on the observed path (lateral offset, heading error, and the
    path 5 m and 10 m ahead) and no wheel torques."""
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        features = obs[4:8]
        action = np.zeros(5, np.float32)
        action[0] = np.clip(weights @ features, -1.0, 1.0)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total, info["ending"]


def test_a_cross_entropy_search_learns_to_drive_the_lane_change():
    env = gym.make("yawlab/LaneChange-v0", speed_kmh=(55.0, 75.0))
    rng = np.random.default_rng(1)
    mean, std = np.zeros(4), np.full(4, 0.5)
    for _ in range(8):
        population = mean + std * rng.standard_normal((16, 4))
        scores = [
            np.mean([lane_change_return(env, w, s)[0] for s in (1, 2, 3)]) for w in population
        ]
        elite = population[np.argsort(scores)[-4:]]
        mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.02
    learned = [lane_change_return(env, mean, s) for s in range(200, 206)]
    untrained = [lane_change_return(env, np.zeros(4), s) for s in range(200, 206)]
    # The untrained law does not steer and leaves the course; the learned one finishes
    # most held-out runs (entry speeds it never saw) with nearly all of the progress reward.
    assert all(e == "left_course" for _, e in untrained)
    assert sum(e == "finished" for _, e in learned) >= 4, learned
    assert np.mean([r for r, _ in learned]) > 0.5, learned
