"""libthorlx in Python: the THOR-LX lower leg, run where analysts work.

    import thorlx
    r = thorlx.run("ball1")                       # a bundled scenario by name
    fz = r.channel("11TIBILELOTHFOZ0")           # NumPy, SI, SAE J211 signs
    req = thorlx.RunRequest.of("ball1").with_parameters({"tibia_compliance_spring.K0": 2.0e6})
    thorlx.run(req).criteria()                   # peaks, Tibia Index, energy error

Descriptions (Model, Scenario, RunRequest) are plain data: they pickle and
rebuild the same run in another process, which is what thorlx.sweep (Dask)
sends to its workers. Errors are thorlx.Error with the library's message.
"""
from ._core import Error, version as __version__
from .descriptions import Model, RunRequest, Scenario
from .run import Result, run
from .analysis import calibrate, compare, diagnose, input_draws

__all__ = ["Error", "Model", "Scenario", "RunRequest", "Result", "run", "compare", "calibrate", "diagnose", "input_draws",
           "__version__"]
