"""Training runs: the loop around the coordinator, metrics, TensorBoard and the summary."""
