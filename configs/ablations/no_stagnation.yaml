# fast.yaml without the `stagnation` feature (steps since the drone's own memory last gained a
# cell): a greedy drone whose observation repeats can loop for ever.
base: ../fast.yaml
name: no_stagnation
world:
  observation:
    features: [paper, time, frontier]
