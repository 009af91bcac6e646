"""Stage 3 -- scene: what to solve, read from TOML or built in Python (``schema``), and its model, built once
(``build``). ``from ancfgen.scene import Scene`` is the entry point; the record types are re-exported here.
"""

from ancfgen.scene.schema import (
    Arc,
    Body,
    BodyClamp,
    BodyDrive,
    BodyPin,
    Clamp,
    DynamicAnalysis,
    EigenAnalysis,
    ElementChoice,
    Fix,
    Force,
    Gravity,
    Initial,
    Line,
    Moment,
    Output,
    Pin,
    Prescribe,
    RheonomicClamp,
    Scene,
    SceneError,
    Sensor,
    TransverseFibres,
)

__all__ = ["Arc", "Body", "BodyClamp", "BodyDrive", "BodyPin", "Clamp", "DynamicAnalysis", "EigenAnalysis",
           "ElementChoice", "Fix", "Force", "Gravity", "Initial", "Line", "Moment", "Output", "Pin", "Prescribe",
           "RheonomicClamp", "Scene", "SceneError", "Sensor", "TransverseFibres"]
