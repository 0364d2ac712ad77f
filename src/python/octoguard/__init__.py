"""octoguard from Python: scenes, the monitor and its reports, with numpy
arrays in and out (docs/python.md).

    import numpy as np, octoguard
    scene = octoguard.load_scene("scenarios/paper/scene.json")
    m = octoguard.Monitor(scene)
    report = m.step(np.zeros(len(m.joint_names)))
    result = m.run(Q)          # Q: cycles x joints, one call
"""
from ._octoguard import Error, Monitor, Scene, load_scene

__all__ = ["Error", "Monitor", "Scene", "load_scene"]
