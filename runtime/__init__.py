"""The runtime room: the PyBullet plant, the closed loop, measures, optimization, reports.

Placeholder until the plant and closed-loop issues land. It may import from ``netspec`` and
``compiler``; nothing to its left imports from it.
"""
