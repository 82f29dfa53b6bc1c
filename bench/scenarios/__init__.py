"""Scenes, plots and pair set-ups that the benchmarks and the tests share, and the benchmarks'
goal report (``goals.finish``: exit non-zero when a printed goal is missed).

Benchmarks import from here, never from ``tests/``; production code (``pipeline/``) imports
nothing from here.
"""
