"""Scenes, plots and pair set-ups that the benchmarks and the tests share.

Benchmarks import from here, never from ``tests/``; production code (``pipeline/``) imports
nothing from here.
"""
