"""Evaluation: paired episodes of learned and baseline teams, statistics and figures."""
