"""Sweeps: grids of train-then-evaluate trials over seeds, on a process pool or Ray."""
