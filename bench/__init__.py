"""Throughput benchmarks of the simulator core and of the trainer."""
