"""The experiment layer: the composed config, the run-folder format and the errors.

It sits above the world (``envs``) and the learners (``agents``), whose config sections it
composes, and below everything that runs experiments (``train``, ``eval``, ``bench``,
``sweeps``, ``cli``).
"""
