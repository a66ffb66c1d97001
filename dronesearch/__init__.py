"""dronesearch: decentralized multi-agent RL for multi-target search by a team of drones."""

__version__ = "0.1.0"
