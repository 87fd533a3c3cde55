"""The plant's expressions, shared by every plant backend: the model's kinematics and muscle paths
(:mod:`.geometry`), Thelen 2003 muscles (:mod:`.muscle`), Hunt-Crossley contact and coordinate
limit forces (:mod:`.contact`), the compiled plant step and sensors (:mod:`.step`), the gait-state
machines (:mod:`.gait`) and what the network reads from a plant state (:mod:`.signals`).

Nothing here imports a physics engine: a backend (PyBullet, OpenSim in its process, a compiled
skeleton) integrates the skeleton; these expressions say what the forces and sensors are.
"""
