"""octoguard from Python: scenes, the monitor and its reports, with numpy
arrays in and out (docs/python.md).

    import numpy as np, octoguard
    scene = octoguard.load_scene("scenarios/paper/scene.json")
    m = octoguard.Monitor(scene)
    report = m.step(np.zeros(len(m.joint_names)))
    result = m.run(Q)          # Q: cycles x joints, one call
    m.report_hash              # as `octoguard run` prints it
    svg = m.render()           # the world after the last cycle
"""
from . import _octoguard
from ._octoguard import (Error, Index, Monitor, Primitive, Scene, box, capsule, core_distance, load_scene,
                         may_be_within, sphere)

__all__ = ["Error", "Index", "Monitor", "Primitive", "Scene", "box", "capsule", "core_distance", "load_scene",
           "may_be_within", "sphere"]
# URDF import, where the build has urdfdom, tinyxml2 and assimp.
HAS_URDF = hasattr(_octoguard, "load_urdf")
if HAS_URDF:
    from ._octoguard import load_urdf  # noqa: F401
    __all__ += ["load_urdf"]
# The exact oracle and case files, where the build has the oracle (CGAL).
HAS_ORACLE = hasattr(_octoguard, "oracle_within")
if HAS_ORACLE:
    from ._octoguard import Case, oracle_distance, oracle_within, read_case  # noqa: F401
    __all__ += ["Case", "oracle_distance", "oracle_within", "read_case"]
