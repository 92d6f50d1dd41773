"""Benchmarks of the compute-heavy stages; run ``python -m landsafe.bench``."""
