# fast.yaml with the coverage memory probed at each cell's centre instead of 1 m inside the
# wall (and the `frontier` features pointing at the centre): the strips along the walls count
# as unswept although the camera saw them.
base: ../fast.yaml
name: centre_probe
world:
  observation:
    coverage_probe: centre
    coverage_wall_inset_m: 0.0
    frontier_target: centre
