"""The search world: config, batched core, observations, and its Gymnasium/PettingZoo faces.

Importing ``dronesearch`` (or ``dronesearch.envs``) registers the single-drone env with
Gymnasium, so ``gymnasium.make("DroneSearch-v0")`` works (the env module loads on first make);
in a fresh process ``gymnasium.make("dronesearch.envs:DroneSearch-v0")`` imports it first.
"""

from gymnasium.envs.registration import register, registry

if "DroneSearch-v0" not in registry:
    register(id="DroneSearch-v0", entry_point="dronesearch.envs.single_drone:SingleDroneEnv")
