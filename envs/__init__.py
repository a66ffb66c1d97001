"""The search world: config, batched core, observations, and its Gymnasium/PettingZoo faces.

Importing ``envs`` registers the single-drone env with Gymnasium, so
``gymnasium.make("DroneSearch-v0")`` works (the env module itself loads on first make).
"""

from gymnasium.envs.registration import register, registry

if "DroneSearch-v0" not in registry:
    register(id="DroneSearch-v0", entry_point="envs.single_drone:SingleDroneEnv")
