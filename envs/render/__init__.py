"""Pictures of the search world: one module per job.

* ``drawing``: one frame of a world in the paper's legend (``render_world``, ``status_line``).
* ``viewer``: the ``human`` window and the ``render()`` of the Gymnasium / PettingZoo envs.
* ``video``: frames to an animated GIF or an MP4 file (``write_video``).
* ``episode``: the recording loop, playing a team's episode and drawing every step.
"""
