"""The runtime room: the scenario assembly (:mod:`runtime.assembly`), plant backends
(:mod:`runtime.backends`), the closed loop and its recorder, measures, gait analysis, reports,
the optimizer and its executors, the imitation stage, ``simulate``, and the command line
(:mod:`runtime.cli`, the top of the import graph).

It may import from ``netspec`` and ``compiler``; nothing to its left imports from it
(``tests/test_design.py``).
"""
