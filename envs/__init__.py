"""The search world: config, batched core, observations, and its Gymnasium/PettingZoo faces.

Importing ``dronesearch`` (or ``dronesearch.envs``) registers the single-drone env with
Gymnasium, so ``gymnasium.make("DroneSearch-v0")`` works (the env module loads on first make);
in a fresh process ``gymnasium.make("dronesearch.envs:DroneSearch-v0")`` imports it first.
``gymnasium.make_vec("DroneSearch-v0", num_envs=B)`` builds the batched ``envs.vector`` env
(the spec's ``vector_entry_point``); ``vectorization_mode="sync"``/``"async"`` wrap B
single envs instead. The spec's ``max_episode_steps`` is the default world's ``max_steps``.
"""

from gymnasium.envs.registration import register, registry

from dronesearch.envs.config import WorldConfig

if "DroneSearch-v0" not in registry:
    register(
        id="DroneSearch-v0",
        entry_point="dronesearch.envs.single_drone:SingleDroneEnv",
        vector_entry_point="dronesearch.envs.vector:DroneSearchVectorEnv",
        max_episode_steps=WorldConfig.model_fields["max_steps"].default,
    )
