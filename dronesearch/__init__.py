"""dronesearch: decentralized multi-agent RL for multi-target search by a team of drones.

The package's layers are its subpackages, each a top-level folder of the repository:
``envs`` (the world) < ``agents`` (the learners) < ``experiment`` (config, run folder,
errors) < ``train``, ``eval``, ``bench`` < ``sweeps`` < ``cli``. See docs/ARCHITECTURE.md.
Importing the package registers the Gymnasium id ``DroneSearch-v0``.
"""

__version__ = "0.3.0"

from dronesearch import envs as envs
