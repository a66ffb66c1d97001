# fast.yaml without the `frontier` features (the direction and distance to the nearest cell of
# the drone's own coverage memory it has not swept, and the share swept).
base: ../fast.yaml
name: no_frontier
world:
  observation:
    features: [paper, time, stagnation]
